#pragma once
// The Prolog program of a task: the domain's types, static facts and task parameters as facts;
// every goal of the domain (goal, constraints, rewards, preconditions, outcomes, the initial
// condition) wrapped in a clause of a generated predicate; and the domain's knowledge base, all
// consulted into a module of the compilation's own. The state query then evaluates a state
// against it in one call.

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "kb_messages.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {

/// The generated predicates, without quotes. One predicate per constraint and reward (not one with
/// an index argument): a message about a predicate gives the place of its first clause, which is
/// then the right one.
namespace generated {
inline const std::string goal = "$rmdp_goal";
inline const std::string initial = "$rmdp_initial";
/// Action k with listed outcomes: its parameters, then its effect variables.
inline std::string listed_action(std::size_t k) {
  return "$rmdp_act_" + std::to_string(k);
}
/// Action k with computed outcomes: its parameters, then the list of o(Prob, Add, Del).
inline std::string computed_action(std::size_t k) {
  return "$rmdp_gen_" + std::to_string(k);
}
/// The `when` conditions of action k with listed outcomes: its parameters, its effect variables,
/// the number J of the condition among the action's (in the order of when_effects()), then the
/// condition's enclosing forall variables, outermost first, padded with J to the action's deepest
/// nesting; true for the ground actions allowed in the state whose condition J holds there, and,
/// with J = -1, for every ground action allowed (the state query asks this predicate instead of
/// listed_action(k), so that the precondition runs once).
inline std::string when_condition(std::size_t k) {
  return "$rmdp_when_" + std::to_string(k);
}
/// The variable of J in a when_condition clause.
inline const std::string when_number = "_RmdpWhen";
inline std::string violated(std::size_t i) {
  return "$rmdp_violated_" + std::to_string(i);
}
inline std::string reward(std::size_t i) {
  return "$rmdp_reward_" + std::to_string(i);
}
/// The condition of action reward i (one with a condition): 0-ary when its pattern has no
/// arguments, else the action's arguments as the pattern gives them, each ground.
inline std::string action_reward(std::size_t i) {
  return "$rmdp_action_reward_" + std::to_string(i);
}
inline std::string terminal(std::size_t i) {
  return "$rmdp_terminal_" + std::to_string(i);
}
}  // namespace generated

/// A task's program, consulted, with what reading its answers needs.
struct LoadedProgram {
  /// The state query of the thread that loaded the program.
  kb::StateQuery state_query;
  /// The fluents (thread-local, so that threads evaluate states at once) and the derived goals of
  /// the state query, as predicate indicators.
  std::vector<std::string> fluents, derived;
  /// Per action with listed outcomes: the variables of its effects that are not parameters, in the
  /// order of the arguments of generated::listed_action(k) after the parameters.
  std::map<std::size_t, std::vector<std::string>> effect_variables;
  /// The variables of a uniform initial condition's templates, in the order of the arguments of
  /// generated::initial.
  std::vector<std::string> initial_variables;

  /// The goal whose solutions are the initial states of a uniform initial condition.
  std::string initial_goal() const;
  /// Another state query like state_query, for the calling thread (a worker of
  /// kb::Engine::parallel).
  kb::StateQuery make_state_query(kb::Engine& engine, const std::string& module) const;
};

/// Writes the program of `domain` for the task `parameters` (name, value in declaration order),
/// consults it into `module` and prepares the state query over the domain's fluents. Registers the
/// generated predicates and texts with `messages` as it goes, so that they can translate what the
/// engine reports. Throws kb::Error as the engine reports it, and DomainError for a derived
/// predicate without a rule.
LoadedProgram load_program(kb::Engine& engine, const std::string& module, const Domain& domain,
                           const std::vector<std::pair<std::string, std::string>>& parameters,
                           KbMessages& messages, const kb::QueryOptions& limits);

/// A `when` effect of an action with listed outcomes.
struct WhenEffect {
  std::size_t action = 0;                     ///< index into Domain::actions
  const EffectSchema* effect = nullptr;       ///< its node in the action's effect tree
  std::vector<std::string> forall_variables;  ///< enclosing, outermost first
};

/// Every `when` effect of the domain, action by action, each action's depth first in source
/// order: the index of one is its number w in generated::when_condition(w).
std::vector<WhenEffect> when_effects(const Domain& domain);

/// The effect variables of a listed action: the variables of its effect atoms that are neither
/// parameters nor (where they are used) variables of an enclosing forall, in order of first use
/// (the `add` and `del` lines of the outcomes first, then their nested effects).
std::vector<std::string> effect_variables(const ActionSchema& action);

/// "FILE:LINE:COLUMN".
std::string where(const SourceLocation& location);

/// `parts` joined by `separator`.
std::string join(const std::vector<std::string>& parts, const char* separator);

/// Whether `name` is a constant that Prolog reads as an integer.
bool is_integer_name(const std::string& name);

}  // namespace rmdp::domain
