#include "rmdp/abstraction/abstraction.hpp"

#include <algorithm>
#include <chrono>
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
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return names[a] < names[b]; });
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && names[order[i]] == names[order[i - 1]])
      throw std::logic_error("abstraction: two abstract states or actions print as '" + names[order[i]] + "'");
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
std::vector<std::string> renumber_by_name(std::vector<T>& items, std::vector<std::string> names, std::vector<Id>& map) {
  const auto rank = order_by_name(names);
  permute(items, rank);
  permute(names, rank);
  for (auto& id : map) id = rank[id];
  return names;
}

template <class Id>
void group(const std::vector<Id>& of, std::size_t groups, std::vector<std::size_t>& offset, std::vector<Id>& member) {
  offset.assign(groups + 1, 0);
  for (Id g : of) ++offset[g + 1];
  for (std::size_t g = 0; g < groups; ++g) offset[g + 1] += offset[g];
  member.resize(of.size());
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t i = 0; i < of.size(); ++i) member[fill[of[i]]++] = static_cast<Id>(i);
}

}  // namespace

Abstraction::Abstraction(const core::TabularRmdp& model, const std::vector<bool>& observed,
                         const AbstractionSettings& settings)
    : model_(&model), settings_(settings), view_(resolve(settings, model.vocabulary(), observed)) {
  const auto started = std::chrono::steady_clock::now();
  const core::Vocabulary& v = model.vocabulary();
  const core::HerbrandBase& base = model.state_atoms();
  detail::Canonicalizer canon(v);

  // --- abstract states -------------------------------------------------------------------------
  // Decoded atoms, memoised by id: [predicate, arguments...] at offset decode(id) of `decoded`.
  // The index is a dense table when the Herbrand base is small next to the model, else a hash map.
  constexpr std::uint32_t unknown = 0xFFFFFFFFu;
  const std::size_t n = model.num_states();
  const bool dense = base.size() <= std::min(std::size_t{1} << 22, std::max(std::size_t{1} << 16, 16 * n));
  std::vector<std::uint32_t> dense_at(dense ? base.size() : 0, unknown);
  std::unordered_map<core::AtomId, std::uint32_t> decoded_at;
  std::vector<std::uint32_t> decoded;
  auto decode = [&](core::AtomId id) -> std::uint32_t {
    std::uint32_t* slot = nullptr;
    if (dense) {
      slot = &dense_at[id];
    } else {
      slot = &decoded_at.try_emplace(id, unknown).first->second;
    }
    if (*slot == unknown) {
      *slot = static_cast<std::uint32_t>(decoded.size());
      const core::Atom atom = base.atom(id);
      decoded.push_back(atom.predicate);
      decoded.insert(decoded.end(), atom.arguments.begin(), atom.arguments.end());
    }
    return *slot;
  };
  sigma_of_.resize(n);
  view_offset_.assign(1, 0);
  KeyMap raw_cache, canonical_index;
  std::vector<std::uint32_t> key, canonical_key;
  std::vector<std::uint32_t> var_of(v.num_constants(), 0), stamp(v.num_constants(), 0);
  std::vector<core::TypeId> var_types;
  detail::Pattern raw, reduced, canonical;
  std::vector<std::string> names;
  for (core::StateId s = 0; s < n; ++s) {
    const std::uint32_t epoch = s + 1;
    key.clear();
    var_types.clear();
    for (const core::AtomId id : model.state_description(s).atoms()) {
      const std::uint32_t at_offset = decode(id);  // may grow `decoded`: take data() after
      const std::uint32_t* d = decoded.data() + at_offset;
      const core::PredicateId p = d[0];
      if (!view_.described[p]) continue;
      view_atom_.push_back(id);
      key.push_back(p);
      const std::size_t arity = v.predicate(p).arity();
      for (std::size_t i = 0; i < arity; ++i) {
        const core::ConstantId c = d[1 + i];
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
    if (const auto hit = raw_cache.find(key); hit != raw_cache.end()) {
      sigma_of_[s] = hit->second;
      continue;
    }
    raw.clear();
    std::size_t i = 0;
    while (key[i] != separator) {
      const core::PredicateId p = key[i];
      const std::size_t arity = v.predicate(p).arity();
      raw.add_atom(p, std::span<const std::uint32_t>(key.data() + i + 1, arity));
      i += 1 + arity;
    }
    raw.var_type = var_types;
    // The raw pattern has distinct atoms (a description is a set and the renaming is injective)
    // and only variables that occur; so has a core.
    if (settings_.semantics == Semantics::core) {
      canon.reduce_to_core(raw, reduced);
      canon.canonicalize(reduced, canonical, canonical_key, true);
    } else {
      canon.canonicalize(raw, canonical, canonical_key, true);
    }
    ++statistics_.distinct_patterns;
    statistics_.max_search_leaves = std::max(statistics_.max_search_leaves, canon.last_leaves());
    const auto [at, fresh] = canonical_index.emplace(canonical_key, static_cast<std::uint32_t>(sigmas_.size()));
    if (fresh) {
      sigmas_.push_back(detail::to_state(canonical));
      names.push_back(to_string(sigmas_.back(), v));
    }
    raw_cache.emplace(key, at->second);
    sigma_of_[s] = at->second;
  }
  sigma_names_ = renumber_by_name(sigmas_, std::move(names), sigma_of_);
  group(sigma_of_, sigmas_.size(), member_offset_, member_);

  // --- abstract actions ------------------------------------------------------------------------
  const core::HerbrandBase& actions = model.action_atoms();
  alpha_of_.resize(model.num_actions());
  KeyMap alpha_index;
  std::vector<std::string> anames;
  for (core::ActionId a = 0; a < model.num_actions(); ++a) {
    const core::Atom atom = actions.atom(model.action_description(a));
    AbstractAction alpha{atom.predicate, {}};
    key.assign(1, atom.predicate);
    std::uint32_t next = 0;
    for (const core::ConstantId c : atom.arguments) {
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

  // --- A_alpha ∩ A^s per state, and the abstract actions of each sigma --------------------------
  entry_offset_.assign(1, 0);
  entry_begin_.assign(1, 0);
  std::vector<std::pair<AbstractActionId, core::ActionId>> pairs;
  for (core::StateId s = 0; s < n; ++s) {
    pairs.clear();
    for (const core::ActionId a : model.allowed_actions(s)) pairs.emplace_back(alpha_of_[a], a);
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
  sigma_alpha_offset_.assign(1, 0);
  std::vector<AbstractActionId> union_of;
  for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) {
    union_of.clear();
    for (const core::StateId s : members(sigma)) {
      if (model.is_goal(s)) continue;
      const auto alphas = instantiable_actions(s);
      union_of.insert(union_of.end(), alphas.begin(), alphas.end());
    }
    std::sort(union_of.begin(), union_of.end());
    union_of.erase(std::unique(union_of.begin(), union_of.end()), union_of.end());
    sigma_alpha_.insert(sigma_alpha_.end(), union_of.begin(), union_of.end());
    sigma_alpha_offset_.push_back(sigma_alpha_.size());
  }
  statistics_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

namespace {
// Names are sorted (order_by_name), so a lookup is a binary search.
std::optional<std::uint32_t> find_name(const std::vector<std::string>& names, std::string_view name) {
  auto it = std::lower_bound(names.begin(), names.end(), name, [](const std::string& a, std::string_view b) { return a < b; });
  if (it == names.end() || *it != name) return std::nullopt;
  return static_cast<std::uint32_t>(it - names.begin());
}
}  // namespace

std::optional<AbstractStateId> Abstraction::find_state(std::string_view name) const { return find_name(sigma_names_, name); }

std::optional<AbstractActionId> Abstraction::find_action(std::string_view name) const { return find_name(alpha_names_, name); }

double Abstraction::mean_abstract_actions() const {
  if (sigmas_.empty()) return 0.0;
  return static_cast<double>(sigma_alpha_.size()) / static_cast<double>(sigmas_.size());
}

Grounding Abstraction::grounding(AbstractActionId alpha, core::StateId s, Rng& rng) const {
  if (s >= num_states()) throw std::invalid_argument("grounding: state " + std::to_string(s) + " out of range");
  if (alpha >= num_abstract_actions())
    throw std::invalid_argument("grounding: abstract action " + std::to_string(alpha) + " out of range");
  const auto candidates = allowed_ground_actions(s, alpha);
  if (!candidates.empty()) return {candidates[uniform_index(rng, candidates.size())], GroundingCase::instantiated};
  const auto allowed = model_->allowed_actions(s);
  if (allowed.empty())
    throw std::invalid_argument("grounding: state " + std::to_string(s) + " (" + model_->state_name(s) + ") has no allowed action");
  return {allowed[uniform_index(rng, allowed.size())], GroundingCase::fallback};
}

}  // namespace rmdp::abstraction
