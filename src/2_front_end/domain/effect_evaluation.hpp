#pragma once
// The outcomes of a ground action whose listed outcomes hold nested effects (`when`, `forall`,
// `probabilistic`, `reward`), by the semantics of docs/dsl.md (mdpsim's): the statements of a
// block combine independently (their distributions multiply: adds and deletes unite, rewards add
// up); `when` applies its block where its condition held in the state before the action;
// `forall` applies its block for every binding of its variables; `probabilistic` applies one
// branch with its probability and nothing with the rest to 1.
//
// The effect trees are compiled once, variables to slots (the action's parameters, its effect
// variables, then forall variables as a stack), so that a state costs no name look-up nor string:
// the when conditions are read from the state query's answers (record_condition) and looked up
// by the slots' prefix.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "state_space.hpp"

namespace rmdp::domain {

/// The most outcomes that the effects of one ground action may have in one state (independent
/// probabilistic effects multiply their branches); beyond it expansion stops with a DomainError.
inline constexpr std::size_t max_effect_outcomes = 1'000'000;

/// One outcome of a ground action's effects.
struct EffectOutcome {
  double probability = 1.0;
  std::vector<AtomId> add;
  std::vector<AtomId> del;
  double reward = 0.0;  ///< the sum of its `reward` statements
};

class EffectEvaluator {
 public:
  /// `effect_variables[k]`: the effect variables of action k in the order of its generated
  /// clause; `states`, `actions`: the Herbrand bases of state atoms and ground actions.
  EffectEvaluator(const Domain& domain,
                  const std::vector<std::vector<std::string>>& effect_variables,
                  const model::HerbrandBase& states, const model::HerbrandBase& actions);

  /// Whether action k has nested effects (else its outcomes are plain add and del lines).
  bool has_effects(std::size_t k) const { return !actions_[k].outcomes.empty(); }

  /// The number of forall variables around when condition w (numbered as when_effects() does).
  std::size_t forall_depth(std::size_t w) const { return forall_depth_[w]; }

  /// Forgets the conditions of the previous state.
  void clear_conditions();
  /// The storage for one answer of when condition w in the current state (its arguments as the
  /// generated clause orders them); fill it, then call sort_conditions() after the last.
  std::vector<ConstantId>& record_condition(std::size_t w);
  void sort_conditions();

  /// The outcomes of action k in the current state, its parameters and effect variables bound
  /// to `bound` (in the order of its generated clause), before merging (an outcome may repeat),
  /// zero probabilities left out. `action` (in the action Herbrand base) names it in errors.
  void outcomes(std::size_t k, const std::vector<ConstantId>& bound, AtomId action,
                std::vector<EffectOutcome>& out);

 private:
  struct Argument {
    bool is_slot = false;
    std::size_t value = 0;  ///< a slot, or a ConstantId
  };
  struct Atom {
    PredicateId predicate = 0;
    std::vector<Argument> arguments;
    SourceLocation location;
  };
  struct Node;
  struct Branch {
    double probability = 0.0;
    std::vector<Node> block;
  };
  struct Node {
    EffectSchema::Kind kind = EffectSchema::Kind::add;
    std::vector<Atom> atoms;
    double reward = 0.0;
    std::size_t when = 0;        ///< the condition's number
    std::size_t key_size = 0;    ///< the condition's arity: the slots it is looked up by
    std::size_t first_slot = 0;  ///< forall: the slot of its first variable
    std::vector<std::vector<ConstantId>> domains;  ///< forall: the constants of each variable
    std::vector<Node> block;
    std::vector<Branch> branches;
    SourceLocation location;
  };
  struct Outcome {
    double probability = 1.0;
    std::vector<Atom> add, del;
    std::vector<Node> block;
  };
  struct Action {
    std::vector<Outcome> outcomes;  ///< empty for an action without nested effects
    std::size_t slots = 0;
    std::size_t bound = 0;  ///< parameters and effect variables: the first slots
  };
  using Distribution = std::vector<EffectOutcome>;

  // Compilation.
  std::vector<Node> compile_block(const std::vector<EffectSchema>& block,
                                  std::vector<std::string>& names, std::size_t& slots);
  Atom compile_atom(const AtomTemplate& t, const std::vector<std::string>& names) const;

  // Evaluation.
  void apply(const Node& node, Distribution& d);
  void apply_block(const std::vector<Node>& block, Distribution& d);
  void apply_forall(const Node& node, std::size_t i, Distribution& d);
  void apply_probabilistic(const Node& node, Distribution& d);
  bool holds(const Node& node) const;
  AtomId instantiate(const Atom& atom) const;
  void check_size(std::size_t outcomes, const SourceLocation& at) const;

  const Domain& d_;
  std::string action_name() const;

  const model::HerbrandBase& states_;
  const model::HerbrandBase& action_base_;
  std::vector<Action> actions_;
  std::vector<std::vector<std::vector<ConstantId>>> conditions_;  // per w: the true tuples
  std::vector<std::size_t> condition_count_;                      // per w: how many are used
  std::vector<std::size_t> forall_depth_;                         // per w
  std::vector<ConstantId> slots_;
  AtomId action_ = 0;  // the ground action being evaluated, for errors
};

}  // namespace rmdp::domain
