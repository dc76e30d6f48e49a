#pragma once
// The compiled abstraction of a task: S_ab, A_ab, the maps s -> sigma and (s, a) -> alpha as flat
// arrays, A_alpha ∩ A^s in CSR form, and grounding().

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction {

/// Which case of the grounding rule of Sections 3.2 and 5.1 produced a ground action.
enum class GroundingCase {
  instantiated,  ///< drawn uniformly from A_alpha ∩ A^s
  fallback,      ///< A_alpha ∩ A^s was empty: drawn uniformly from A^s
};

/// a = grounding(alpha, s) and how it was obtained.
struct Grounding {
  ActionId action = 0;
  GroundingCase kind = GroundingCase::instantiated;
  bool fallback() const { return kind == GroundingCase::fallback; }
};

/// What building the abstraction did.
struct AbstractionStatistics {
  double seconds = 0.0;  ///< wall time of the constructor
  std::size_t distinct_patterns =
      0;  ///< abstracted descriptions canonicalised (the rest hit a cache)
  std::size_t max_search_leaves = 0;  ///< largest symmetry search of one canonical labelling
  /// Linked actions: (description, action atom) combinations whose link needed an embedding search
  /// (sigma with automorphisms, or a folded core); every other pair reads the canonical labelling.
  std::size_t link_searches = 0;
};

/// The abstraction of a compiled RMDP (Section 3): every ground state s is mapped to its abstract
/// state sigma (the canonical form of its abstracted observed description, or of that
/// description's core under Semantics::core), and every ground action a taken in s to its abstract
/// action alpha: its predicate with fresh variables for the arguments of abstracted types
/// (ActionVariables::fresh, the default: alpha depends on a alone), or with the variables sigma
/// uses for those constants of a that occur in s's description and fresh ones for the others
/// (ActionVariables::linked: alpha depends on (s, a); docs/abstraction.md, "Linked abstract
/// actions", has the rule for sigma with automorphisms and for cores).
///
/// In linked mode alpha's variables are sigma's: `goToDoor(Y)` means "go to the door that is Y in
/// sigma", so one name stands for different things in different abstract states, and A_ab is the
/// set of distinct names over all sigma. The per-pair map is the primary one (alpha_of(s, a),
/// alpha_of_pair()); alpha_of(a) and action_map() exist only in fresh mode.
///
/// Ids: abstract states and actions are numbered in the (bytewise) order of their printed names, so
/// that two tasks with the same S_ab (A_ab) number them alike; transfer should still match them by
/// name. Everything a learner touches is a flat array or a CSR slice.
///
/// The abstraction keeps a reference to the model, which must outlive it.
class Abstraction {
 public:
  /// `observed`: per PredicateId, the compiled task's mask (CompiledTask::observed); empty means
  /// every state predicate is observed. Throws rmdp::SettingsError on bad settings (see resolve()),
  /// also naming AbstractionSettings::explore_except when its exclusions leave a sigma that had
  /// abstract actions to explore with none.
  explicit Abstraction(const model::TabularRmdp& model, const std::vector<bool>& observed = {},
                       const AbstractionSettings& settings = {});
  Abstraction(model::TabularRmdp&&, const std::vector<bool>& = {},
              const AbstractionSettings& = {}) = delete;

  const model::TabularRmdp& model() const { return *model_; }
  const model::Vocabulary& vocabulary() const { return model_->vocabulary(); }
  const AbstractionSettings& settings() const { return settings_; }
  const DescriptionView& view() const { return view_; }
  const AbstractionStatistics& statistics() const { return statistics_; }

  std::size_t num_states() const { return sigma_of_.size(); }          ///< |S|
  std::size_t num_actions() const { return model_->num_actions(); }    ///< |A|
  std::size_t num_abstract_states() const { return sigmas_.size(); }   ///< |S_ab|
  std::size_t num_abstract_actions() const { return alphas_.size(); }  ///< |A_ab|

  /// sigma with s in S_sigma.
  AbstractStateId sigma_of(StateId s) const { return sigma_of_[s]; }
  std::span<const AbstractStateId> state_map() const { return sigma_of_; }
  /// True with ActionVariables::linked: alpha depends on (s, a).
  bool linked() const { return linked_; }
  /// Fresh mode: alpha with a in A_alpha. In linked mode a ground action has no alpha of its own
  /// (d5 is Y in one state and unseen in the next): throws std::logic_error; use alpha_of(s, a).
  AbstractActionId alpha_of(ActionId a) const {
    if (linked_) throw_per_action("alpha_of(a)");
    return alpha_of_[a];
  }
  /// Fresh mode: alpha_of(a) for every a. Linked mode: throws std::logic_error (see alpha_of(a)).
  std::span<const AbstractActionId> action_map() const {
    if (linked_) throw_per_action("action_map()");
    return alpha_of_;
  }
  /// alpha of the ground action a taken in s: what learners translate experience with (Algorithms 2
  /// to 4). Fresh mode: alpha_of(a), for any a. Linked mode: the pair's alpha, found through the
  /// model's pair index (O(1) with its dense table, else O(|A^s|)); throws std::invalid_argument
  /// when a is not in A^s (only the pairs of the model are abstracted).
  AbstractActionId alpha_of(StateId s, ActionId a) const {
    if (!linked_) return alpha_of_[a];
    const std::size_t pair = model_->pair_index(s, a);
    if (pair == model_->num_pairs()) throw_not_allowed(s, a);
    return alpha_of_pair_[pair];
  }
  /// alpha of pair `pair` = (s, k-th action of A^s), pair = model().pair_begin(s) + k: O(1), in
  /// both modes. The fastest translation for a learner that knows the pair index.
  AbstractActionId alpha_of_pair(std::size_t pair) const { return alpha_of_pair_[pair]; }
  /// alpha_of_pair(p) for every pair p of the model.
  std::span<const AbstractActionId> pair_map() const { return alpha_of_pair_; }

  /// S_sigma, increasing.
  std::span<const StateId> members(AbstractStateId sigma) const {
    return {member_.data() + member_offset_[sigma],
            member_offset_[sigma + 1] - member_offset_[sigma]};
  }
  /// A_alpha, increasing. Fresh mode: the ground actions whose alpha is alpha (the A_alpha are
  /// disjoint and cover A). Linked mode: the ground actions that are alpha's image in at least one
  /// state, alpha_of(s, a) == alpha for some s with a in A^s; a ground action may be in several
  /// A_alpha (`goToDoor(Y)` in one state, `goToDoor(Z)` in another) and one allowed nowhere is in
  /// none.
  std::span<const ActionId> ground_actions(AbstractActionId alpha) const {
    return {alpha_member_.data() + alpha_member_offset_[alpha],
            alpha_member_offset_[alpha + 1] - alpha_member_offset_[alpha]};
  }
  const AbstractState& state(AbstractStateId sigma) const { return sigmas_.at(sigma); }
  const AbstractAction& action(AbstractActionId alpha) const { return alphas_.at(alpha); }
  /// `inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal`
  const std::string& state_name(AbstractStateId sigma) const { return sigma_names_.at(sigma); }
  /// `goToDoorAppGoal(X)`; in linked mode the variables are those of the sigma it is taken in.
  const std::string& action_name(AbstractActionId alpha) const { return alpha_names_.at(alpha); }
  /// The sigma printed as `name` (exactly), if any.
  std::optional<AbstractStateId> find_state(std::string_view name) const;
  std::optional<AbstractActionId> find_action(std::string_view name) const;

  /// {alpha : A_alpha ∩ A^s non-empty}, increasing, with A^s as the model stores it. In linked mode
  /// A_alpha ∩ A^s means the a in A^s with alpha_of(s, a) == alpha, so this is {alpha_of(s, a) : a
  /// in A^s}.
  std::span<const AbstractActionId> instantiable_actions(StateId s) const {
    return {entry_alpha_.data() + entry_offset_[s], entry_offset_[s + 1] - entry_offset_[s]};
  }
  /// A_alpha ∩ A^s, increasing; empty when alpha cannot be instantiated in s. In linked mode the a
  /// in A^s whose linked alpha in s is alpha (not every a of A_alpha ∩ A^s: goToDoor(d7) may be in
  /// A_goToDoor(Y) through another state, yet be goToDoor(Z) here).
  std::span<const ActionId> allowed_ground_actions(StateId s, AbstractActionId alpha) const {
    for (std::size_t e = entry_offset_[s]; e < entry_offset_[s + 1]; ++e)
      if (entry_alpha_[e] == alpha)
        return {grouped_action_.data() + entry_begin_[e], entry_begin_[e + 1] - entry_begin_[e]};
    return {};
  }
  /// The abstract actions sigma explores (the paper's per-sigma action set, Section 5.1),
  /// increasing: those instantiable in at least one non-goal member of S_sigma, or, with
  /// AbstractionSettings::explore_by, in a non-goal state of any sigma of the same context, or,
  /// with AbstractionSettings::explore_all, every alpha of A_ab; in each case less the action
  /// predicates AbstractionSettings::explore_except rules out for sigma's atoms. Empty when every
  /// member is a goal. Grounding one that is not instantiable in s falls back to A^s.
  std::span<const AbstractActionId> abstract_actions(AbstractStateId sigma) const {
    return {sigma_alpha_.data() + sigma_alpha_offset_[sigma],
            sigma_alpha_offset_[sigma + 1] - sigma_alpha_offset_[sigma]};
  }
  /// Mean of |abstract_actions(sigma)| over S_ab.
  double mean_abstract_actions() const;

  /// The description of s that is abstracted: its atoms of described predicates, increasing.
  std::span<const AtomId> description(StateId s) const {
    return {view_atom_.data() + view_offset_[s], view_offset_[s + 1] - view_offset_[s]};
  }

  /// grounding(alpha, s) of Section 3.2 with the rule of Section 5.1: uniform over A_alpha ∩ A^s
  /// (allowed_ground_actions(s, alpha), so linked in linked mode), or, when that is empty, uniform
  /// over A^s (reported as GroundingCase::fallback).
  /// Draws: exactly one uniform_index over the chosen set. Throws std::invalid_argument when alpha
  /// or s is out of range or A^s is empty.
  Grounding grounding(AbstractActionId alpha, StateId s, Rng& rng) const;

 private:
  // The constructor's phases, in order.
  std::vector<std::string> abstract_states();
  void abstract_actions_linked(std::vector<std::string> names);
  void abstract_actions_fresh();
  void index_instantiable_actions();
  std::vector<std::size_t> explore_groups(std::size_t& groups) const;
  std::vector<PredicateId> excluded_action_predicates(AbstractStateId sigma) const;
  void collect_explored_actions();

  [[noreturn]] static void throw_per_action(const char* what);
  [[noreturn]] void throw_not_allowed(StateId s, ActionId a) const;

  const model::TabularRmdp* model_;
  AbstractionSettings settings_;
  DescriptionView view_;
  AbstractionStatistics statistics_;

  std::vector<AbstractStateId> sigma_of_;
  bool linked_ = false;
  std::vector<AbstractActionId> alpha_of_;       // fresh mode only: per ground action
  std::vector<AbstractActionId> alpha_of_pair_;  // per (s, a) pair of the model, both modes
  std::vector<AbstractState> sigmas_;
  std::vector<std::string> sigma_names_;
  std::vector<AbstractAction> alphas_;
  std::vector<std::string> alpha_names_;
  std::vector<std::size_t> member_offset_;
  std::vector<StateId> member_;
  std::vector<std::size_t> alpha_member_offset_;
  std::vector<ActionId> alpha_member_;
  // Per state s: entries entry_offset_[s] .. entry_offset_[s+1], one per instantiable alpha, whose
  // ground actions are grouped_action_[entry_begin_[e] .. entry_begin_[e+1]).
  std::vector<std::size_t> entry_offset_;
  std::vector<AbstractActionId> entry_alpha_;
  std::vector<std::size_t> entry_begin_;
  std::vector<ActionId> grouped_action_;
  std::vector<std::size_t> sigma_alpha_offset_;
  std::vector<AbstractActionId> sigma_alpha_;
  std::vector<std::size_t> view_offset_;
  std::vector<AtomId> view_atom_;
};

}  // namespace rmdp::abstraction
