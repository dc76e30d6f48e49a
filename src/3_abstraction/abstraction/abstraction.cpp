#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "pattern.hpp"
#include "state_builder.hpp"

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

// CSR of `of` (item -> group): members of each group in increasing item order.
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

}  // namespace

Abstraction::Abstraction(const model::TabularRmdp& model, const std::vector<bool>& observed,
                         const AbstractionSettings& settings)
    : model_(&model),
      settings_(settings),
      view_(resolve(settings, model.vocabulary(), observed)),
      linked_(settings.action_variables == ActionVariables::linked) {
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::string> alpha_names = abstract_states();
  if (linked_)
    abstract_actions_linked(std::move(alpha_names));
  else
    abstract_actions_fresh();
  index_instantiable_actions();
  collect_explored_actions();
  statistics_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

// Every state's sigma, in name order; in linked mode also every pair's alpha, whose names (in
// discovery order) it returns.
std::vector<std::string> Abstraction::abstract_states() {
  detail::StateBuilder states(*model_, view_, settings_.semantics, linked_);
  states.run(statistics_);
  sigma_of_ = std::move(states.sigma_of);
  sigmas_ = std::move(states.sigmas);
  view_offset_ = std::move(states.view_offset);
  view_atom_ = std::move(states.view_atom);
  alpha_of_pair_ = std::move(states.alpha_of_pair);
  alphas_ = std::move(states.alphas);
  sigma_names_ = renumber_by_name(sigmas_, std::move(states.sigma_names), sigma_of_);
  group(sigma_of_, sigmas_.size(), member_offset_, member_);
  return std::move(states.alpha_names);
}

void Abstraction::abstract_actions_linked(std::vector<std::string> names) {
  const model::TabularRmdp& model = *model_;
  alpha_names_ = renumber_by_name(alphas_, std::move(names), alpha_of_pair_);
  // A_alpha: the ground actions that are alpha's image in at least one state (they may be in
  // several A_alpha). alpha_of_ stays empty: a per-action alpha does not exist.
  std::vector<std::pair<AbstractActionId, ActionId>> images;
  images.reserve(model.num_pairs());
  for (StateId s = 0; s < model.num_states(); ++s) {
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
}

void Abstraction::abstract_actions_fresh() {
  const model::TabularRmdp& model = *model_;
  const model::Vocabulary& v = model.vocabulary();
  const model::HerbrandBase& actions = model.action_atoms();
  KeyMap alpha_index;
  std::vector<std::uint32_t> key;
  std::vector<std::string> names;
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
      names.push_back(to_string(alpha, v));
      alphas_.push_back(std::move(alpha));
    }
    alpha_of_[a] = at->second;
  }
  alpha_names_ = renumber_by_name(alphas_, std::move(names), alpha_of_);
  group(alpha_of_, alphas_.size(), alpha_member_offset_, alpha_member_);
  // The per-pair view of the same map, so that alpha_of_pair() serves both modes.
  alpha_of_pair_.resize(model.num_pairs());
  for (StateId s = 0; s < model.num_states(); ++s) {
    const auto allowed = model.allowed_actions(s);
    for (std::size_t j = 0; j < allowed.size(); ++j)
      alpha_of_pair_[model.pair_begin(s) + j] = alpha_of_[allowed[j]];
  }
}

// A_alpha ∩ A^s per state.
void Abstraction::index_instantiable_actions() {
  const model::TabularRmdp& model = *model_;
  entry_offset_.assign(1, 0);
  entry_begin_.assign(1, 0);
  std::vector<std::pair<AbstractActionId, ActionId>> pairs;
  for (StateId s = 0; s < model.num_states(); ++s) {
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
}

// The explore group of each sigma: its own, or with explore_by the sigmas of its context (its
// atoms of explore_by predicates, variables ignored). Returns the group per sigma and sets
// `groups` to their number.
std::vector<std::size_t> Abstraction::explore_groups(std::size_t& groups) const {
  std::vector<std::size_t> group(sigmas_.size());
  groups = 0;
  if (settings_.explore_by.empty()) {
    for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) group[sigma] = groups++;
    return group;
  }
  std::map<std::vector<std::pair<PredicateId, std::vector<ConstantId>>>, std::size_t> context_group;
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
  return group;
}

// The action predicates explore_except rules out in sigma: those paired with a predicate of one
// of its atoms.
std::vector<PredicateId> Abstraction::excluded_action_predicates(AbstractStateId sigma) const {
  std::vector<PredicateId> out;
  for (const auto& [state_predicate, action_predicate] : view_.explore_exclusions)
    for (const AbstractAtom& atom : sigmas_[sigma].atoms)
      if (atom.predicate == state_predicate) {
        out.push_back(action_predicate);
        break;
      }
  return out;
}

// The abstract actions each sigma explores: the union of instantiable_actions over the non-terminal
// states (neither goal nor terminal) of its explore group, or with explore_all every alpha of A_ab;
// less those of the action predicates explore_except rules out in sigma.
void Abstraction::collect_explored_actions() {
  const model::TabularRmdp& model = *model_;
  std::size_t groups = 0;
  const std::vector<std::size_t> group = explore_groups(groups);
  std::vector<std::vector<AbstractActionId>> group_alphas(groups);
  for (StateId s = 0; s < model.num_states() && !settings_.explore_all; ++s) {
    if (model.is_terminal(s)) continue;
    const auto alphas = instantiable_actions(s);
    std::vector<AbstractActionId>& into = group_alphas[group[sigma_of_[s]]];
    into.insert(into.end(), alphas.begin(), alphas.end());
  }
  std::vector<AbstractActionId> every(alphas_.size());
  std::iota(every.begin(), every.end(), AbstractActionId{0});
  sigma_alpha_offset_.assign(1, 0);
  std::vector<AbstractActionId> union_of;
  for (AbstractStateId sigma = 0; sigma < sigmas_.size(); ++sigma) {
    bool has_non_goal = false;
    for (const StateId s : members(sigma)) has_non_goal = has_non_goal || !model.is_terminal(s);
    union_of.clear();
    // A sigma whose members are all goals or terminal explores nothing: the episode has ended
    // there.
    if (has_non_goal) union_of = settings_.explore_all ? every : group_alphas[group[sigma]];
    std::sort(union_of.begin(), union_of.end());
    union_of.erase(std::unique(union_of.begin(), union_of.end()), union_of.end());
    const std::vector<PredicateId> excluded = excluded_action_predicates(sigma);
    const bool had_actions = !union_of.empty();
    std::erase_if(union_of, [&](AbstractActionId alpha) {
      return std::find(excluded.begin(), excluded.end(), alphas_[alpha].predicate) !=
             excluded.end();
    });
    if (had_actions && union_of.empty())
      throw SettingsError(
          "AbstractionSettings::explore_except",
          "leaves the abstract state '" + sigma_names_[sigma] + "' no abstract action to explore");
    sigma_alpha_.insert(sigma_alpha_.end(), union_of.begin(), union_of.end());
    sigma_alpha_offset_.push_back(sigma_alpha_.size());
  }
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
