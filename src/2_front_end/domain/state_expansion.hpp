#pragma once
// One step of a compilation's breadth-first search: a state's fluents go to the state query, and
// what comes back (derived atoms, the goal test, rewards, violated constraints, each allowed
// ground action with its outcomes) is checked and recorded in the state space, new successor
// states queued. Also the initial states the search starts from.

#include <cstddef>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "effect_evaluation.hpp"
#include "kb_messages.hpp"
#include "kb_symbols.hpp"
#include "prolog_program.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "state_space.hpp"

namespace rmdp::domain {

/// What a compilation's search works with, owned by the compiler.
struct SearchContext {
  const Domain& domain;
  kb::Engine& engine;
  const std::string& module;
  const kb::QueryOptions& limits;
  const KbMessages& messages;
  const KbSymbols& symbols;
  LoadedProgram& program;
  const model::HerbrandBase& states;
  const model::HerbrandBase& actions;
};

class StateExpander {
 public:
  StateExpander(const SearchContext& context, StateSpace& space);

  /// Interns b0's states with their probabilities. Throws DomainError when there is none, or for
  /// a binding of the initial condition that is not a constant; kb::Error as the engine reports
  /// it.
  void add_initial_states();

  /// Evaluates state s and records what the query says of it (see the header comment). Throws
  /// DomainError (a violated constraint, an ill-typed or non-constant answer, outcomes that are
  /// not determined by the ground action or whose probabilities do not sum to 1) and kb::Error
  /// translated by the context's messages.
  void expand(std::size_t s);

  /// States checked against every constraint: expanded states x constraints.
  std::size_t constraint_checks() const { return constraint_checks_; }

 private:
  // A ground action: the index of its schema and its arguments.
  using GroundAction = std::pair<std::size_t, std::vector<ConstantId>>;

  void evaluate(const FluentSet& fluents);
  void check_constraints(const FluentSet& fluents) const;
  std::map<GroundAction, std::vector<ConstantId>> read_state(std::size_t s,
                                                             const FluentSet& fluents);
  std::vector<ConstantId> constants_of(const kb::GroundAtom& g, const FluentSet& fluents) const;
  bool read_reward_or_terminal(std::size_t s, const kb::GroundAtom& g, const FluentSet& fluents);
  double action_reward(AtomId action) const;
  static bool matches(const std::vector<TemplateTerm>& pattern,
                      const std::vector<ConstantId>& args);
  void add_listed_outcomes(std::size_t s, const FluentSet& fluents,
                           const std::map<GroundAction, std::vector<ConstantId>>& listed);
  std::map<GroundAction, std::vector<const kb::Value*>> computed_outcomes(
      const FluentSet& fluents) const;
  [[noreturn]] void fail_on_term(const kb::Value& t, const FluentSet& fluents) const;
  void add_computed_outcomes(std::size_t s, const FluentSet& fluents, const GroundAction& action,
                             const std::vector<const kb::Value*>& rows);
  double probability_of(const kb::Value& prob, const ActionSchema& a,
                        const std::string& name) const;
  static FluentSet apply(const FluentSet& fluents, std::vector<AtomId> add,
                         std::vector<AtomId> del);
  /// `effect_reward`: R(s, a, s') of the outcome's own `reward` statements.
  void add_transition(std::size_t s, AtomId action, FluentSet next, double probability,
                      double effect_reward = 0.0);
  void add_effect_outcomes(std::size_t s, const FluentSet& fluents, std::size_t k,
                           const std::vector<ConstantId>& params,
                           const std::vector<ConstantId>& bound);
  void record_condition(const kb::GroundAtom& g, std::size_t k, const FluentSet& fluents,
                        std::map<GroundAction, std::vector<ConstantId>>& listed);
  void add_listed(std::map<GroundAction, std::vector<ConstantId>>& listed, std::size_t k,
                  const std::vector<ConstantId>& args, const FluentSet& fluents) const;

  std::string describe(const FluentSet& fluents) const;
  std::string action_name(std::size_t k, const std::vector<ConstantId>& args) const;
  AtomId atom_id(PredicateId p, const std::vector<ConstantId>& args, const SourceLocation& at,
                 const std::string& what) const;
  AtomId instantiate(const AtomTemplate& t, const std::map<std::string, ConstantId>& binding,
                     const std::string& action) const;
  std::vector<AtomId> effect_atoms(const kb::Value& list, const ActionSchema& a,
                                   const std::string& action) const;

  SearchContext c_;
  const Domain& d_;
  const model::Vocabulary& v_;
  StateSpace& space_;
  std::vector<kb::GroundAtom> atoms_;  // the query's answers for the state being expanded
  std::vector<kb::Value> terms_;
  std::size_t constraint_checks_ = 0;
  EffectEvaluator effects_;
  std::vector<EffectOutcome> effect_outcomes_;  // reused from one ground action to the next
  std::vector<ConstantId> effect_binding_;
  std::vector<std::size_t> when_base_;  // per action: the number of its first when condition
  // The (action reward, arguments) whose condition holds in the state being expanded (arguments
  // empty for a pattern without arguments).
  std::set<std::pair<std::size_t, std::vector<ConstantId>>> reward_conditions_;
};

}  // namespace rmdp::domain
