#include "state_builder.hpp"

#include <algorithm>

namespace rmdp::abstraction::detail {
namespace {

constexpr std::uint32_t separator = 0xFFFFFFFFu;
constexpr std::uint32_t unknown = 0xFFFFFFFFu;

}  // namespace

StateBuilder::StateBuilder(const model::TabularRmdp& model, const DescriptionView& view,
                           Semantics semantics, bool linked)
    : model_(model),
      v_(model.vocabulary()),
      view_(view),
      semantics_(semantics),
      linked_(linked),
      canon_(model.vocabulary()),
      cores_(model.vocabulary()) {
  const std::size_t n = model.num_states();
  const std::size_t atoms = model.state_atoms().size();
  dense_ = atoms <= std::min(std::size_t{1} << 22, std::max(std::size_t{1} << 16, 16 * n));
  dense_at_.assign(dense_ ? atoms : 0, unknown);
  var_of_.assign(v_.num_constants(), 0);
  stamp_.assign(v_.num_constants(), 0);
}

std::uint32_t StateBuilder::decode(AtomId id) {
  std::uint32_t* slot = nullptr;
  if (dense_) {
    slot = &dense_at_[id];
  } else {
    slot = &decoded_at_.try_emplace(id, unknown).first->second;
  }
  if (*slot == unknown) {
    *slot = static_cast<std::uint32_t>(decoded_.size());
    const model::Atom atom = model_.state_atoms().atom(id);
    decoded_.push_back(atom.predicate);
    decoded_.insert(decoded_.end(), atom.arguments.begin(), atom.arguments.end());
  }
  return *slot;
}

void StateBuilder::run(AbstractionStatistics& statistics) {
  const std::size_t n = model_.num_states();
  sigma_of.resize(n);
  view_offset.assign(1, 0);
  if (linked_) decode_actions();
  for (StateId s = 0; s < n; ++s) {
    const std::uint32_t epoch = s + 1;
    describe(s, epoch);
    bool seen_before = false;
    const std::uint32_t r = classify(seen_before, statistics);
    sigma_of[s] = raw_sigma_[r];
    if (linked_) link_actions(s, r, seen_before, epoch, statistics);
  }
}

// The raw key of s: its described atoms with each abstracted constant replaced by a variable
// numbered in order of first appearance, then the variables' types.
void StateBuilder::describe(StateId s, std::uint32_t epoch) {
  key_.clear();
  var_types_.clear();
  for (const AtomId id : model_.state_description(s).atoms()) {
    const std::uint32_t at_offset = decode(id);  // may grow `decoded_`: take data() after
    const std::uint32_t* d = decoded_.data() + at_offset;
    const PredicateId p = d[0];
    if (!view_.described[p]) continue;
    view_atom.push_back(id);
    key_.push_back(p);
    const std::size_t arity = v_.predicate(p).arity();
    for (std::size_t i = 0; i < arity; ++i) {
      const ConstantId c = d[1 + i];
      if (!view_.abstracted_constant[c]) {
        key_.push_back(c);
        continue;
      }
      if (stamp_[c] != epoch) {
        stamp_[c] = epoch;
        var_of_[c] = static_cast<std::uint32_t>(var_types_.size());
        var_types_.push_back(v_.constant(c).type);
      }
      key_.push_back(var_bit | var_of_[c]);
    }
  }
  view_offset.push_back(view_atom.size());
  key_.push_back(separator);
  key_.insert(key_.end(), var_types_.begin(), var_types_.end());
}

void StateBuilder::raw_pattern_of_key(Pattern& out) const {
  out.clear();
  std::size_t i = 0;
  while (key_[i] != separator) {
    const PredicateId p = key_[i];
    const std::size_t arity = v_.predicate(p).arity();
    out.add_atom(p, std::span<const std::uint32_t>(key_.data() + i + 1, arity));
    i += 1 + arity;
  }
  out.var_type = var_types_;
}

// The raw pattern of the current key (found or added), canonicalised into its sigma when new.
std::uint32_t StateBuilder::classify(bool& seen_before, AbstractionStatistics& statistics) {
  if (const auto hit = raw_cache_.find(key_); hit != raw_cache_.end()) {
    seen_before = true;
    return hit->second;
  }
  raw_pattern_of_key(raw_);
  // The raw pattern has distinct atoms (a description is a set and the renaming is injective)
  // and only variables that occur; so has a core. A raw pattern that is its own core is
  // canonicalised itself rather than its (renumbered) core: the same canonical form, and the
  // labelling then speaks of the raw variables, which linked actions need.
  bool folded = false;
  if (semantics_ == Semantics::core) {
    cores_.reduce(raw_, reduced_);
    folded = reduced_.num_atoms() < raw_.num_atoms();
  }
  canon_.canonicalize(folded ? reduced_ : raw_, canonical_, canonical_key_, true);
  ++statistics.distinct_patterns;
  statistics.max_search_leaves = std::max(statistics.max_search_leaves, canon_.last_leaves());
  const auto [at, fresh] =
      canonical_index_.emplace(canonical_key_, static_cast<std::uint32_t>(sigmas.size()));
  if (fresh) {
    sigmas.push_back(to_state(canonical_));
    sigma_names.push_back(to_string(sigmas.back(), v_));
    if (linked_) sigma_pattern_.push_back(canonical_);
  }
  const auto r = static_cast<std::uint32_t>(raw_sigma_.size());
  raw_sigma_.push_back(at->second);
  if (linked_) {
    // One embedding of sigma exactly when the raw pattern is sigma up to renaming and has no
    // non-trivial automorphism; it is then the inverse of the canonical labelling.
    if (!folded && canon_.last_rigid()) {
      raw_link_offset_.push_back(raw_link_.size());
      raw_link_.insert(raw_link_.end(), canon_.last_renaming().begin(),
                       canon_.last_renaming().end());
    } else {
      raw_link_offset_.push_back(unique_link_none);
    }
  }
  raw_cache_.emplace(key_, r);
  return r;
}

void StateBuilder::decode_actions() {
  action_offset_.assign(1, 0);
  for (ActionId a = 0; a < model_.num_actions(); ++a) {
    const model::Atom atom = model_.action_atoms().atom(model_.action_description(a));
    action_terms_.push_back(atom.predicate);
    action_terms_.insert(action_terms_.end(), atom.arguments.begin(), atom.arguments.end());
    action_offset_.push_back(static_cast<std::uint32_t>(action_terms_.size()));
  }
  alpha_of_pair.resize(model_.num_pairs());
}

std::span<const std::uint32_t> StateBuilder::action_atom(ActionId a) const {
  return {action_terms_.data() + action_offset_[a], action_offset_[a + 1] - action_offset_[a]};
}

// alpha of the given terms ([predicate, terms...]) in linked mode: interned by the terms.
std::uint32_t StateBuilder::intern_alpha(std::span<const std::uint32_t> terms) {
  alpha_key_.assign(terms.begin(), terms.end());
  const auto [at, fresh] =
      alpha_index_.emplace(alpha_key_, static_cast<std::uint32_t>(alphas.size()));
  if (fresh) {
    AbstractAction alpha{terms[0], {}};
    for (std::size_t i = 1; i < terms.size(); ++i)
      alpha.arguments.push_back(is_var(terms[i]) ? Term::variable(var_index(terms[i]))
                                                 : Term::constant(terms[i]));
    alpha_names.push_back(to_string(alpha, v_));
    alphas.push_back(std::move(alpha));
  }
  return at->second;
}

// raw_args_ = the arguments of `atom` in the description's numbering; constants outside the
// description get raw variables from nraw on.
void StateBuilder::raw_args_of(std::span<const std::uint32_t> atom, std::uint32_t epoch,
                               std::uint32_t nraw) {
  raw_args_.clear();
  std::uint32_t outside = nraw;
  for (std::size_t i = 1; i < atom.size(); ++i) {
    const ConstantId c = atom[i];
    if (!view_.abstracted_constant[c]) {
      raw_args_.push_back(c);
      continue;
    }
    if (stamp_[c] != epoch) {
      // Outside the description: stamped too, so that a repeated constant keeps its variable.
      stamp_[c] = epoch;
      var_of_[c] = outside++;
    }
    raw_args_.push_back(var_bit | var_of_[c]);
  }
  // Undo the stamps of the constants outside the description, so that the next action of s
  // does not see them as part of it.
  for (std::size_t i = 1; i < atom.size(); ++i)
    if (view_.abstracted_constant[atom[i]] && var_of_[atom[i]] >= nraw) stamp_[atom[i]] = 0;
}

// The linked alpha of each (s, a), a in A^s.
void StateBuilder::link_actions(StateId s, std::uint32_t r, bool seen_before, std::uint32_t epoch,
                                AbstractionStatistics& statistics) {
  const auto nraw = static_cast<std::uint32_t>(var_types_.size());
  const auto allowed = model_.allowed_actions(s);
  const Pattern& sigma = sigma_pattern_[raw_sigma_[r]];
  const auto k = static_cast<std::uint32_t>(sigma.num_vars());
  bool raw_built = false, prepared = false;  // for the searches of this state's actions
  for (std::size_t j = 0; j < allowed.size(); ++j) {
    const std::span<const std::uint32_t> atom = action_atom(allowed[j]);
    raw_args_of(atom, epoch, nraw);
    std::uint32_t alpha = 0;
    if (raw_link_offset_[r] != unique_link_none) {
      link_by_map(raw_args_,
                  std::span<const std::uint32_t>(raw_link_.data() + raw_link_offset_[r], nraw), k,
                  alpha_terms_);
      alpha_terms_.insert(alpha_terms_.begin(), atom[0]);
      alpha = intern_alpha(alpha_terms_);
    } else {
      // The result depends on the raw pattern and the raw action atom only, so it is cached by
      // both; but only from a raw pattern's second state on: most raw patterns of a large
      // varied task occur once, and caching them would cost more than it saves.
      KeyMap::iterator cached = searched_.end();
      if (seen_before) {
        search_key_.assign(1, r);
        search_key_.push_back(atom[0]);
        search_key_.insert(search_key_.end(), raw_args_.begin(), raw_args_.end());
        cached = searched_.find(search_key_);
      }
      if (cached != searched_.end()) {
        alpha = cached->second;
      } else {
        if (!raw_built) raw_pattern_of_key(raw_);
        raw_built = true;
        statistics.link_searches +=
            link_by_search(sigma, raw_, raw_args_, v_, search_, prepared, scratch_, alpha_terms_);
        alpha_terms_.insert(alpha_terms_.begin(), atom[0]);
        alpha = intern_alpha(alpha_terms_);
        if (seen_before) searched_.emplace(search_key_, alpha);
      }
    }
    alpha_of_pair[model_.pair_begin(s) + j] = alpha;
  }
}

}  // namespace rmdp::abstraction::detail
