#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::domain {

using dsl::ast::SourceLocation;
using dsl::ast::SourceText;

/// A semantic error in a domain file (unknown name, wrong arity, type mismatch, duplicate, bad
/// probability, ...). what() reads like a syntax error:
/// `FILE:LINE:COLUMN: error: MESSAGE`, then the source line and a caret when the file is readable.
class DomainError : public Error {
 public:
  DomainError(SourceLocation location, std::string message);
  const SourceLocation& location() const noexcept { return location_; }
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation location_;
  std::string message_;
};

/// Values for task parameters, (name, value) pairs in the order given; when a name is given twice
/// the later value wins. A parameter not given keeps its declared default.
using TaskAssignment = std::vector<std::pair<std::string, std::string>>;

/// A task assignment check() or compile() cannot use: a name the domain declares no parameter of,
/// a value that is not a constant of the parameter's type, not a number, not a count, or a number
/// that puts a probability of the domain outside [0, 1]. what() is "task parameter 'NAME' =
/// 'VALUE': PROBLEM"; an application shows the assignment as its user wrote it instead.
class TaskParameterError : public Error {
 public:
  TaskParameterError(std::string parameter, std::string value, std::string problem);
  const std::string& parameter() const noexcept { return parameter_; }
  const std::string& value() const noexcept { return value_; }
  /// E.g. "'x' is not a constant of type 'cell'".
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string parameter_, value_, problem_;
};

/// How a state predicate gets its truth value (Section 2's P_S, split as the DSL declares it).
enum class StateRole { fluent, derived };

/// An argument of an atom template: a Prolog variable, or a constant of the vocabulary.
struct TemplateTerm {
  bool is_variable = false;
  std::string variable;     ///< when is_variable
  ConstantId constant = 0;  ///< otherwise
};

/// A state atom with variables (action effects, initial templates), type-checked where it can be.
struct AtomTemplate {
  PredicateId predicate = 0;
  std::vector<TemplateTerm> arguments;
  SourceLocation location;
};

struct EffectSchema;

/// A variable of a `forall` effect with its type: it ranges over the constants of the type
/// (subtypes included).
struct EffectVariable {
  std::string name;
  TypeId type = 0;
  SourceLocation location;
};

/// `p { effects }` of a probabilistic effect.
struct EffectBranch {
  double probability = 0.0;
  std::vector<EffectSchema> effects;
  SourceLocation location;
};

/// One checked statement of a nested effect block. The fields that matter depend on `kind`:
///  - add, del: `atoms` (variables: action parameters, enclosing forall variables, or effect
///    variables that the precondition binds);
///  - reward: `reward`, paid as R(s, a, s') += reward by the transitions the statement is part of;
///  - when: `condition` (a Prolog goal read in the state before the action, never an
///    intermediate one) and `effects`, which apply only where the condition holds;
///  - forall: `variables` and `effects`, applied together for every binding of the variables;
///  - probabilistic: `branches`, one of which applies with its probability (nothing with the
///    rest to 1).
/// Statements of one block combine independently (their outcome distributions multiply); a
/// successor is (s \ deletes) ∪ adds: an add wins over a delete of the same atom.
struct EffectSchema {
  enum class Kind : std::uint8_t { add, del, reward, when, forall, probabilistic };
  Kind kind = Kind::add;
  std::vector<AtomTemplate> atoms;
  double reward = 0.0;
  SourceText condition;
  std::vector<EffectVariable> variables;
  std::vector<EffectSchema> effects;
  std::vector<EffectBranch> branches;
  SourceLocation location;
};

/// One probabilistic outcome of an action schema: probability, atoms added, atoms deleted (the
/// `add` and `del` lines directly in the outcome), and the outcome's other statements in source
/// order (`effects`: rewards, conditional, universal and nested probabilistic effects), which
/// combine independently with the lines.
struct OutcomeSchema {
  double probability = 1.0;
  std::vector<AtomTemplate> add;
  std::vector<AtomTemplate> del;
  SourceLocation location;
  std::vector<EffectSchema> effects;
};

/// An action schema of P_A with typed parameters, a Prolog precondition, and either listed
/// outcomes or a knowledge-base goal that computes them (binding Prob, Add, Del).
struct ActionSchema {
  PredicateId predicate = 0;
  std::vector<std::string> parameters;  ///< variable names, in argument order
  std::optional<SourceText> precondition;
  std::vector<OutcomeSchema> outcomes;  ///< empty when outcome_generator is set
  std::optional<SourceText> outcome_generator;
  SourceLocation location;
  /// The precondition holds every parameter's type guard, placed by the front end
  /// (ast::Action::guarded_precondition): the compiler writes none before it.
  bool guarded = false;
};

/// A static (background) predicate: part of the knowledge base B, not of the state.
struct StaticPredicate {
  std::string name;
  std::vector<TypeId> argument_types;
  SourceLocation location;
};

/// A ground fact of a static predicate.
struct StaticFact {
  std::size_t predicate = 0;  ///< index into Domain::statics
  std::vector<ConstantId> arguments;
  SourceLocation location;
};

/// A named integrity constraint: a goal that must never succeed in a valid state.
struct Constraint {
  std::string name;
  SourceText goal;
  SourceLocation location;
};

/// R(s) += value in every state where condition holds.
struct StateReward {
  double value = 0.0;
  SourceText condition;
  SourceLocation location;
};

/// R(s, a, s') += value for every ground action of `action` that matches the pattern
/// `arguments` (empty: every ground action of it; else one term per argument, a constant matching
/// itself and a variable any constant, the same variable the same constant) in a state s where
/// `condition`, with the pattern's variables bound to the action's arguments, holds.
struct ActionReward {
  double value = 0.0;
  PredicateId action = 0;
  std::vector<TemplateTerm> arguments;
  std::optional<SourceText> condition;
  SourceLocation location;
};

/// b0: uniform over the fluent sets built from `templates` for every solution of `where`, or the
/// listed states with their probabilities.
struct InitialDistribution {
  bool uniform = true;
  std::vector<AtomTemplate> templates;
  std::optional<SourceText> where;
  std::vector<std::pair<double, std::vector<AtomTemplate>>> states;
  SourceLocation location;
};

/// A task parameter (`parameter goal : cell = c4;`), visible in Prolog as param(goal, Value).
struct Parameter {
  /// A constant of a type; a real number (`parameter slip : number = 0.25;`); an integer from 0
  /// (`parameter n : count = 4;`), which may also be a range's last bound.
  enum class Kind : std::uint32_t { constant, number, count };
  std::string name;
  TypeId type = 0;               ///< Kind::constant only
  ConstantId default_value = 0;  ///< Kind::constant only
  SourceLocation location;
  Kind kind = Kind::constant;
  /// Kind::number and Kind::count: the value the domain was checked with (the task's, else the
  /// default), already in the probabilities, rewards and constants it determines.
  double value = 0.0;
};

/// A checked domain: the vocabulary Sigma (state predicates = fluents and derived, action
/// predicates), the knowledge base B (static facts, Prolog sources, constraints), action schemas,
/// reward, goal, b0, gamma, H and the task parameters. Plain data, handed to the compiler.
struct Domain {
  std::string name;
  SourceLocation location;
  std::shared_ptr<model::Vocabulary> vocabulary;
  std::vector<StateRole> role;              ///< per PredicateId (meaningful for state predicates)
  std::vector<bool> observed;               ///< per PredicateId: part of the observed description
  std::vector<SourceLocation> declared_at;  ///< per PredicateId
  std::vector<StaticPredicate> statics;
  std::vector<StaticFact> facts;
  std::vector<SourceText> knowledge_base;  ///< Prolog sources in order (blocks and .pl files)
  std::vector<Constraint> constraints;
  std::vector<ActionSchema> actions;
  std::vector<StateReward> state_rewards;
  std::vector<ActionReward> action_rewards;
  std::optional<SourceText> goal;
  /// `terminal` conditions: a reachable state where one holds, and that is not a goal, ends the
  /// episode without being a goal.
  std::vector<SourceText> terminals;
  InitialDistribution initial;
  double discount = 0.95;
  std::size_t horizon = 500;
  std::vector<Parameter> parameters;

  std::vector<PredicateId> fluents() const;
  std::vector<PredicateId> derived() const;
};

/// The largest number of constants of a domain (all `constants` blocks together); beyond it the
/// checker stops at the constant that exceeds it, before the vocabulary grows further.
inline constexpr std::size_t max_constants = 1'000'000;

/// Resolves the names of a parsed file and checks them: every type, constant and predicate
/// declared once and known where used, arities and argument types, outcome probabilities in
/// [0, 1] summing to 1 (1e-9), gamma in [0, 1), H >= 1, exactly one domain, goal and initial.
/// Throws DomainError at the offending location.
/// The task's values of number and count parameters are part of the checked domain (they decide
/// probabilities, rewards and the constants of count ranges), so check() takes the task: its
/// names must be parameters of the file and its values for number and count parameters must be
/// numbers and counts (else TaskParameterError, as compile() reports it); the values of constant
/// parameters are checked by compile(), which must be given the same task.
Domain check(const dsl::ast::File& file, const TaskAssignment& task = {});

/// parse_file + check; a PPDDL file (.pddl, .ppddl) is lowered instead of parsed, with its
/// problem in the same file (domain_file.hpp gives the problem file, discount and horizon).
Domain load_domain(const std::string& path, const TaskAssignment& task = {});

}  // namespace rmdp::domain
