#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "pattern.hpp"

namespace rmdp::abstraction {
namespace {

using detail::KeyHash;
using KeyMap = std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash>;

constexpr std::uint32_t separator = 0xFFFFFFFFu;

// New ids 0..n-1 in the (bytewise) order of the names; returns old -> new.
std::vector<std::uint32_t> order_by_name(const std::vector<std::string>& names) {
  std::vector<std::uint32_t> order(names.size()), rank(names.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return names[a] < names[b]; });
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && names[order[i]] == names[order[i - 1]])
      throw std::logic_error("abstraction: two abstract states or actions print as '" +
                             names[order[i]] + "'");
    rank[order[i]] = static_cast<std::uint32_t>(i);
  }
  return rank;
}

template <class T>
void permute(std::vector<T>& items, const std::vector<std::uint32_t>& rank) {
  std::vector<T> out(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) out[rank[i]] = std::move(items[i]);
  items = std::move(out);
}

// CSR of `of` (item -> group): members of each group in increasing item order.
// Renumbers items in name order (so ids do not depend on discovery order), remapping `map` to the
// new ids; returns the sorted names.
template <class T, class Id>
std::vector<std::string> renumber_by_name(std::vector<T>& items, std::vector<std::string> names,
                                          std::vector<Id>& map) {
  const auto rank = order_by_name(names);
  permute(items, rank);
  permute(names, rank);
  for (auto& id : map) id = rank[id];
  return names;
}

template <class Id>
void group(const std::vector<Id>& of, std::size_t groups, std::vector<std::size_t>& offset,
           std::vector<Id>& member) {
  offset.assign(groups + 1, 0);
  for (Id g : of) ++offset[g + 1];
  for (std::size_t g = 0; g < groups; ++g) offset[g + 1] += offset[g];
  member.resize(of.size());
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t i = 0; i < of.size(); ++i) member[fill[of[i]]++] = static_cast<Id>(i);
}

// --- linked abstract actions ------------------------------------------------------------------
//
// The ground action's atom is abstracted with the description's numbering: an abstracted constant
// that occurs in the description is raw variable var_of[c]; one that does not gets a raw variable
// past the description's (the same constant, the same one). link_* turn those raw terms into
// alpha's terms: variable v < k of sigma (linked), k + j for the j-th distinct unlinked variable
// (fresh, named after sigma's k variables), constants unchanged.

constexpr std::uint32_t unlinked = detail::HomSearch::unbound;

// sigma's variable of raw variable x is link[x] (unlinked: not in the description's image of
// sigma); raw variables past link.size() are constants outside the description.
void link_by_map(std::span<const std::uint32_t> raw_args, std::span<const std::uint32_t> link,
                 std::uint32_t k, std::vector<std::uint32_t>& out) {
  out.clear();
  std::uint32_t fresh = k;
  for (std::size_t i = 0; i < raw_args.size(); ++i) {
    const std::uint32_t t = raw_args[i];
    if (!detail::is_var(t)) {
      out.push_back(t);
      continue;
    }
    const std::uint32_t x = detail::var_index(t);
    if (x < link.size() && link[x] != unlinked) {
      out.push_back(detail::var_bit | link[x]);
      continue;
    }
    // Unlinked: the fresh variable of its first position (action atoms are short).
    std::size_t first = 0;
    while (raw_args[first] != t) ++first;
    out.push_back(first < i ? out[first] : (detail::var_bit | fresh++));
  }
}

// The canonical link when sigma has several embeddings into the raw description (automorphisms of
// sigma, or several copies of a core): over all injective, type-respecting homomorphisms e of sigma
// into the raw description, the raw action atom with e^-1 applied to the variables in e's image and
// fresh variables elsewhere, taking the lexicographically smallest result (variables compared by
// index, every linked variable before every fresh one). Greedy by position, which is exact for a
// lexicographic minimum: the raw variables of the action in order of first appearance each take the
// smallest sigma variable some embedding compatible with the earlier choices sends onto them, or
// stay unlinked (then every compatible embedding misses them, and they are blocked).
// Buffers of link_by_search, reused across calls (it runs once per symmetric (s, a) pair).
struct LinkScratch {
  std::vector<std::uint32_t> preset, map, link;
  std::vector<std::uint8_t> blocked, decided;
};

// Returns whether it searched (false: every argument was ground or outside the description).
// `prepared`: `search` already holds the candidates of (sigma, raw), shared by the actions of a
// state.
bool link_by_search(const detail::Pattern& sigma, const detail::Pattern& raw,
                    std::span<const std::uint32_t> raw_args, const model::Vocabulary& vocabulary,
                    detail::HomSearch& search, bool& prepared, LinkScratch& scratch,
                    std::vector<std::uint32_t>& out) {
  const std::size_t k = sigma.num_vars(), nraw = raw.num_vars();
  // Only constants outside the description (an unseen door): all fresh, nothing to search.
  const auto in_description = [&](std::uint32_t t) {
    return detail::is_var(t) && detail::var_index(t) < nraw;
  };
  if (std::none_of(raw_args.begin(), raw_args.end(), in_description)) {
    link_by_map(raw_args, {}, static_cast<std::uint32_t>(k), out);
    return false;
  }
  if (!prepared) search.prepare(sigma, raw, vocabulary);
  prepared = true;
  auto& [preset, map, link, blocked, decided] = scratch;
  preset.assign(k, unlinked);
  link.assign(nraw, unlinked);
  blocked.assign(nraw, 0);
  decided.assign(nraw, 0);
  for (const std::uint32_t t : raw_args) {
    if (!detail::is_var(t)) continue;
    const std::uint32_t x = detail::var_index(t);
    if (x >= nraw || decided[x]) continue;  // outside the description, or already linked
    decided[x] = 1;
    for (std::uint32_t v = 0; v < k; ++v) {
      if (preset[v] != unlinked || sigma.var_type[v] != raw.var_type[x]) continue;
      preset[v] = detail::var_bit | x;
      if (search.solve({}, map, true, &preset, &blocked)) {
        link[x] = v;
        break;
      }
      preset[v] = unlinked;
    }
    if (link[x] == unlinked) blocked[x] = 1;
  }
  link_by_map(raw_args, link, static_cast<std::uint32_t>(k), out);
  return true;
}

}  // namespace

Abstraction::Abstraction(const model::TabularRmdp& model, const std::vector<bool>& observed,
                         const AbstractionSettings& settings)
    : model_(&model),
      settings_(settings),
      view_(resolve(settings, model.vocabulary(), observed)),
      linked_(settings.action_variables == ActionVariables::linked) {
  const auto started = std::chrono::steady_clock::now();
  const model::Vocabulary& v = model.vocabulary();
  const model::HerbrandBase& base = model.state_atoms();
  detail::Canonicalizer canon(v);

  // --- abstract states -------------------------------------------------------------------------
  // Decoded atoms, memoised by id: [predicate, arguments...] at offset decode(id) of `decoded`.
  // The index is a dense table when the Herbrand base is small next to the model, else a hash map.
  constexpr std::uint32_t unknown = 0xFFFFFFFFu;
  const std::size_t n = model.num_states();
  const bool linked = linked_;
  const bool dense =
      base.size() <= std::min(std::size_t{1} << 22, std::max(std::size_t{1} << 16, 16 * n));
  std::vector<std::uint32_t> dense_at(dense ? base.size() : 0, unknown);
  std::unordered_map<AtomId, std::uint32_t> decoded_at;
  std::vector<std::uint32_t> decoded;
  auto decode = [&](AtomId id) -> std::uint32_t {
    std::uint32_t* slot = nullptr;
    if (dense) {
      slot = &dense_at[id];
    } else {
      slot = &decoded_at.try_emplace(id, unknown).first->second;
    }
    if (*slot == unknown) {
      *slot = static_cast<std::uint32_t>(decoded.size());
      const model::Atom atom = base.atom(id);
      decoded.push_back(atom.predicate);
      decoded.insert(decoded.end(), atom.arguments.begin(), atom.arguments.end());
    }
    return *slot;
  };
  sigma_of_.resize(n);
  view_offset_.assign(1, 0);
  // Raw patterns (key -> index into raw_sigma); per raw pattern its sigma and, in linked mode, how
  // its variables are linked: raw_link[raw_link_offset[r] ..] is raw variable -> sigma variable
  // when sigma has exactly one embedding into the raw pattern, and raw_link_offset[r] ==
  // unique_link_none when the link needs a search (link_by_search).
  constexpr std::size_t unique_link_none = ~std::size_t{0};
  KeyMap raw_cache, canonical_index;
  std::vector<std::uint32_t> raw_sigma;
  std::vector<std::size_t> raw_link_offset;
  std::vector<std::uint32_t> raw_link;
  std::vector<detail::Pattern>
      sigma_pattern;  // linked mode: the canonical patterns, by discovery id
  std::vector<std::uint32_t> key, canonical_key;
  std::vector<std::uint32_t> var_of(v.num_constants(), 0), stamp(v.num_constants(), 0);
  std::vector<TypeId> var_types;
  detail::Pattern raw, reduced, canonical;
  std::vector<std::string> names;

  // Linked mode: the ground actions' atoms decoded once, alpha interned by its terms, and
  // alpha_of_pair_ filled state by state (discovery ids, renumbered by name below).
  const model::HerbrandBase& actions = model.action_atoms();
  std::vector<std::uint32_t> action_offset, action_terms;
  KeyMap alpha_index, searched;
  std::vector<std::string> anames;
  std::vector<std::uint32_t> raw_args, alpha_terms, alpha_key, search_key;
  detail::HomSearch search;
  LinkScratch scratch;
  if (linked) {
    action_offset.assign(1, 0);
    for (ActionId a = 0; a < model.num_actions(); ++a) {
      const model::Atom atom = actions.atom(model.action_description(a));
      action_terms.push_back(atom.predicate);
      action_terms.insert(action_terms.end(), atom.arguments.begin(), atom.arguments.end());
      action_offset.push_back(static_cast<std::uint32_t>(action_terms.size()));
    }
    alpha_of_pair_.resize(model.num_pairs());
  }
  // alpha of the given terms ([predicate, terms...]) in linked mode: interned by the terms.
  auto intern_alpha = [&](std::span<const std::uint32_t> terms) -> std::uint32_t {
    alpha_key.assign(terms.begin(), terms.end());
    const auto [at, fresh] =
        alpha_index.emplace(alpha_key, static_cast<std::uint32_t>(alphas_.size()));
    if (fresh) {
      AbstractAction alpha{terms[0], {}};
      for (std::size_t i = 1; i < terms.size(); ++i)
        alpha.arguments.push_back(detail::is_var(terms[i])
                                      ? Term::variable(detail::var_index(terms[i]))
                                      : Term::constant(terms[i]));
      anames.push_back(to_string(alpha, v));
      alphas_.push_back(std::move(alpha));
    }
    return at->second;
  };
  auto raw_pattern_of_key = [&](detail::Pattern& out) {
    out.clear();
    std::size_t i = 0;
    while (key[i] != separator) {
      const PredicateId p = key[i];
      const std::size_t arity = v.predicate(p).arity();
      out.add_atom(p, std::span<const std::uint32_t>(key.data() + i + 1, arity));
      i += 1 + arity;
    }
    out.var_type = var_types;
  };

  for (StateId s = 0; s < n; ++s) {
    const std::uint32_t epoch = s + 1;
    key.clear();
    var_types.clear();
    for (const AtomId id : model.state_description(s).atoms()) {
      const std::uint32_t at_offset = decode(id);  // may grow `decoded`: take data() after
      const std::uint32_t* d = decoded.data() + at_offset;
      const PredicateId p = d[0];
      if (!view_.described[p]) continue;
      view_atom_.push_back(id);
      key.push_back(p);
      const std::size_t arity = v.predicate(p).arity();
      for (std::size_t i = 0; i < arity; ++i) {
        const ConstantId c = d[1 + i];
        if (!view_.abstracted_constant[c]) {
          key.push_back(c);
          continue;
        }
        if (stamp[c] != epoch) {
          stamp[c] = epoch;
          var_of[c] = static_cast<std::uint32_t>(var_types.size());
          var_types.push_back(v.constant(c).type);
        }
        key.push_back(detail::var_bit | var_of[c]);
      }
    }
    view_offset_.push_back(view_atom_.size());
    key.push_back(separator);
    key.insert(key.end(), var_types.begin(), var_types.end());
    std::uint32_t r = 0;
    bool seen_before = false;
    if (const auto hit = raw_cache.find(key); hit != raw_cache.end()) {
      r = hit->second;
      seen_before = true;
    } else {
      raw_pattern_of_key(raw);
      // The raw pattern has distinct atoms (a description is a set and the renaming is injective)
      // and only variables that occur; so has a core. A raw pattern that is its own core is
      // canonicalised itself rather than its (renumbered) core: the same canonical form, and the
      // labelling then speaks of the raw variables, which linked actions need.
      bool folded = false;
      if (settings_.semantics == Semantics::core) {
        canon.reduce_to_core(raw, reduced);
        folded = reduced.num_atoms() < raw.num_atoms();
      }
      canon.canonicalize(folded ? reduced : raw, canonical, canonical_key, true);
      ++statistics_.distinct_patterns;
      statistics_.max_search_leaves = std::max(statistics_.max_search_leaves, canon.last_leaves());
      const auto [at, fresh] =
          canonical_index.emplace(canonical_key, static_cast<std::uint32_t>(sigmas_.size()));
      if (fresh) {
        sigmas_.push_back(detail::to_state(canonical));
        names.push_back(to_string(sigmas_.back(), v));
        if (linked) sigma_pattern.push_back(canonical);
      }
      r = static_cast<std::uint32_t>(raw_sigma.size());
      raw_sigma.push_back(at->second);
      if (linked) {
        // One embedding of sigma exactly when the raw pattern is sigma up to renaming and has no
        // non-trivial automorphism; it is then the inverse of the canonical labelling.
        if (!folded && canon.last_rigid()) {
          raw_link_offset.push_back(raw_link.size());
          raw_link.insert(raw_link.end(), canon.last_renaming().begin(),
                          canon.last_renaming().end());
        } else {
          raw_link_offset.push_back(unique_link_none);
        }
      }
      raw_cache.emplace(key, r);
    }
    sigma_of_[s] = raw_sigma[r];
    if (!linked) continue;

    // --- the linked alpha of each (s, a), a in A^s ---
    const std::uint32_t nraw = static_cast<std::uint32_t>(var_types.size());
    const auto allowed = model.allowed_actions(s);
    bool raw_built = false, prepared = false;  // for the searches of this state's actions
    for (std::size_t j = 0; j < allowed.size(); ++j) {
      const std::span<const std::uint32_t> atom(
          action_terms.data() + action_offset[allowed[j]],
          action_offset[allowed[j] + 1] - action_offset[allowed[j]]);
      raw_args.clear();
      std::uint32_t outside = nraw;  // raw variables of constants outside the description
      for (std::size_t i = 1; i < atom.size(); ++i) {
        const ConstantId c = atom[i];
        if (!view_.abstracted_constant[c]) {
          raw_args.push_back(c);
          continue;
        }
        if (stamp[c] != epoch) {
          // Outside the description: stamped too, so that a repeated constant keeps its variable.
          stamp[c] = epoch;
          var_of[c] = outside++;
        }
        raw_args.push_back(detail::var_bit | var_of[c]);
      }
      // Undo the stamps of the constants outside the description, so that the next action of s
      // does not see them as part of it.
      for (std::size_t i = 1; i < atom.size(); ++i)
        if (view_.abstracted_constant[atom[i]] && var_of[atom[i]] >= nraw) stamp[atom[i]] = 0;
      const std::uint32_t k = static_cast<std::uint32_t>(sigma_pattern[raw_sigma[r]].num_vars());
      std::uint32_t alpha = 0;
      if (raw_link_offset[r] != unique_link_none) {
        link_by_map(raw_args,
                    std::span<const std::uint32_t>(raw_link.data() + raw_link_offset[r], nraw), k,
                    alpha_terms);
        alpha_terms.insert(alpha_terms.begin(), atom[0]);
        alpha = intern_alpha(alpha_terms);
      } else {
        // The result depends on the raw pattern and the raw action atom only, so it is cached by
        // both; but only from a raw pattern's second state on: most raw patterns of a large
        // varied task occur once, and caching them would cost more than it saves.
        std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash>::iterator cached =
            searched.end();
        if (seen_before) {
          search_key.assign(1, r);
          search_key.push_back(atom[0]);
          search_key.insert(search_key.end(), raw_args.begin(), raw_args.end());
          cached = searched.find(search_key);
        }
        if (cached != searched.end()) {
          alpha = cached->second;
        } else {
          if (!raw_built) raw_pattern_of_key(raw);
          raw_built = true;
          statistics_.link_searches += link_by_search(sigma_pattern[raw_sigma[r]], raw, raw_args, v,
                                                      search, prepared, scratch, alpha_terms);
          alpha_terms.insert(alpha_terms.begin(), atom[0]);
          alpha = intern_alpha(alpha_terms);
          if (seen_before) searched.emplace(search_key, alpha);
        }
      }
      alpha_of_pair_[model.pair_begin(s) + j] = alpha;
    }
  }
  sigma_names_ = renumber_by_name(sigmas_, std::move(names), sigma_of_);
  group(sigma_of_, sigmas_.size(), member_offset_, member_);

  // --- abstract actions ------------------------------------------------------------------------
  if (linked) {
    alpha_names_ = renumber_by_name(alphas_, std::move(anames), alpha_of_pair_);
    // A_alpha: the ground actions that are alpha's image in at least one state (they may be in
    // several A_alpha). alpha_of_ stays empty: a per-action alpha does not exist.
    std::vector<std::pair<AbstractActionId, ActionId>> images;
    images.reserve(model.num_pairs());
    for (StateId s = 0; s < n; ++s) {
      const auto allowed = model.allowed_actions(s);
      for (std::size_t j = 0; j < allowed.size(); ++j)
        images.emplace_back(alpha_of_pair_[model.pair_begin(s) + j], allowed[j]);
    }
    std::sort(images.begin(), images.end());
    images.erase(std::unique(images.begin(), images.end()), images.end());
    alpha_member_offset_.assign(alphas_.size() + 1, 0);
    alpha_member_.clear();
    for (const auto& [alpha, a] : images) {
      ++alpha_member_offset_[alpha + 1];
      alpha_member_.push_back(a);
    }
    for (std::size_t i = 0; i < alphas_.size(); ++i)
      alpha_member_offset_[i + 1] += alpha_member_offset_[i];
  } else {
    alpha_of_.resize(model.num_actions());
    for (ActionId a = 0; a < model.num_actions(); ++a) {
      const model::Atom atom = actions.atom(model.action_description(a));
      AbstractAction alpha{atom.predicate, {}};
      key.assign(1, atom.predicate);
      std::uint32_t next = 0;
      for (const ConstantId c : atom.arguments) {
        const bool abstracted = view_.abstracted_constant[c];
        alpha.arguments.push_back(abstracted ? Term::variable(next++) : Term::constant(c));
        key.push_back(abstracted ? separator : c);
      }
      const auto [at, fresh] = alpha_index.emplace(key, static_cast<std::uint32_t>(alphas_.size()));
      if (fresh) {
        anames.push_back(to_string(alpha, v));
        alphas_.push_back(std::move(alpha));
      }
      alpha_of_[a] = at->second;
    }
    alpha_names_ = renumber_by_name(alphas_, std::move(anames), alpha_of_);
    group(alpha_of_, alphas_.size(), alpha_member_offset_, alpha_member_);
    // The per-pair view of the same map, so that alpha_of_pair() serves both modes.
    alpha_of_pair_.resize(model.num_pairs());
    for (StateId s = 0; s < n; ++s) {
      const auto allowed = model.allowed_actions(s);
      for (std::size_t j = 0; j < allowed.size(); ++j)
        alpha_of_pair_[model.pair_begin(s) + j] = alpha_of_[allowed[j]];
    }
  }

  // --- A_alpha ∩ A^s per state, and the abstract actions of each sigma --------------------------
  entry_offset_.assign(1, 0);
  entry_begin_.assign(1, 0);
  std::vector<std::pair<AbstractActionId, ActionId>> pairs;
  for (StateId s = 0; s < n; ++s) {
    pairs.clear();
    const auto allowed = model.allowed_actions(s);
    for (std::size_t j = 0; j < allowed.size(); ++j)
      pairs.emplace_back(alpha_of_pair_[model.pair_begin(s) + j], allowed[j]);
    std::sort(pairs.begin(), pairs.end());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (i == 0 || pairs[i].first != pairs[i - 1].first) {
        if (i > 0) entry_begin_.push_back(grouped_action_.size());
        entry_alpha_.push_back(pairs[i].first);
      }
      grouped_action_.push_back(pairs[i].second);
    }
    if (!pairs.empty()) entry_begin_.push_back(grouped_action_.size());
    entry_offset_.push_back(entry_alpha_.size());
  }
  // The abstract actions each sigma explores: the union of instantiable_actions over the non-goal
  // states of its group — its own members, or with explore_by every sigma of the same context.
  std::vector<std::size_t> group(sigmas_.size());
  std::size_t groups = 0;
  if (settings_.explore_by.empty()) {
    for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) group[sigma] = groups++;
  } else {
    std::map<std::vector<std::pair<PredicateId, std::vector<ConstantId>>>, std::size_t>
        context_group;
    for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) {
      std::vector<std::pair<PredicateId, std::vector<ConstantId>>> context;
      for (const AbstractAtom& atom : sigmas_[sigma].atoms) {
        if (!view_.explore_context[atom.predicate]) continue;
        std::vector<ConstantId> ground;  // the ground arguments; variables are ignored
        for (const Term& t : atom.arguments)
          if (!t.is_variable) ground.push_back(t.index);
        context.emplace_back(atom.predicate, std::move(ground));
      }
      std::sort(context.begin(), context.end());
      group[sigma] = context_group.emplace(std::move(context), context_group.size()).first->second;
    }
    groups = context_group.size();
  }
  std::vector<std::vector<AbstractActionId>> group_alphas(groups);
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    const auto alphas = instantiable_actions(s);
    std::vector<AbstractActionId>& into = group_alphas[group[sigma_of_[s]]];
    into.insert(into.end(), alphas.begin(), alphas.end());
  }
  sigma_alpha_offset_.assign(1, 0);
  std::vector<AbstractActionId> union_of;
  for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) {
    bool has_non_goal = false;
    for (const StateId s : members(sigma)) has_non_goal = has_non_goal || !model.is_goal(s);
    union_of.clear();
    // A sigma whose members are all goals explores nothing: the episode has ended there.
    if (has_non_goal) union_of = group_alphas[group[sigma]];
    std::sort(union_of.begin(), union_of.end());
    union_of.erase(std::unique(union_of.begin(), union_of.end()), union_of.end());
    sigma_alpha_.insert(sigma_alpha_.end(), union_of.begin(), union_of.end());
    sigma_alpha_offset_.push_back(sigma_alpha_.size());
  }
  statistics_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

namespace {
// Names are sorted (order_by_name), so a lookup is a binary search.
std::optional<std::uint32_t> find_name(const std::vector<std::string>& names,
                                       std::string_view name) {
  auto it = std::lower_bound(names.begin(), names.end(), name,
                             [](const std::string& a, std::string_view b) { return a < b; });
  if (it == names.end() || *it != name) return std::nullopt;
  return static_cast<std::uint32_t>(it - names.begin());
}
}  // namespace

std::optional<AbstractStateId> Abstraction::find_state(std::string_view name) const {
  return find_name(sigma_names_, name);
}

std::optional<AbstractActionId> Abstraction::find_action(std::string_view name) const {
  return find_name(alpha_names_, name);
}

void Abstraction::throw_per_action(const char* what) {
  throw std::logic_error(std::string("Abstraction::") + what +
                         ": with linked action variables alpha depends on the state; use "
                         "alpha_of(s, a) or alpha_of_pair(p)");
}

void Abstraction::throw_not_allowed(StateId s, ActionId a) const {
  if (s >= num_states() || a >= num_actions())
    throw std::invalid_argument("Abstraction::alpha_of(s, a): state " + std::to_string(s) +
                                " or action " + std::to_string(a) + " out of range");
  throw std::invalid_argument("Abstraction::alpha_of(s, a): " + model_->action_name(a) +
                              " is not allowed in state " + std::to_string(s) + " (" +
                              model_->state_name(s) +
                              "); linked abstract actions exist for (s, a) pairs only");
}

double Abstraction::mean_abstract_actions() const {
  if (sigmas_.empty()) return 0.0;
  return static_cast<double>(sigma_alpha_.size()) / static_cast<double>(sigmas_.size());
}

Grounding Abstraction::grounding(AbstractActionId alpha, StateId s, Rng& rng) const {
  if (s >= num_states())
    throw std::invalid_argument("grounding: state " + std::to_string(s) + " out of range");
  if (alpha >= num_abstract_actions())
    throw std::invalid_argument("grounding: abstract action " + std::to_string(alpha) +
                                " out of range");
  const auto candidates = allowed_ground_actions(s, alpha);
  if (!candidates.empty())
    return {candidates[uniform_index(rng, candidates.size())], GroundingCase::instantiated};
  const auto allowed = model_->allowed_actions(s);
  if (allowed.empty())
    throw std::invalid_argument("grounding: state " + std::to_string(s) + " (" +
                                model_->state_name(s) + ") has no allowed action");
  return {allowed[uniform_index(rng, allowed.size())], GroundingCase::fallback};
}

}  // namespace rmdp::abstraction
