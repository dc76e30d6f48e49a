#pragma once
// Abstract states and actions as conjunctions with typed variables (Section 3.1), their canonical
// form and their printed form in the paper's notation.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction {

/// Index of an abstract state sigma of an Abstraction, 0..|S_ab|-1.
using AbstractStateId = StateId;
/// Index of an abstract action alpha of an Abstraction, 0..|A_ab|-1.
using AbstractActionId = ActionId;

/// A term of an abstract atom: a variable (index into the conjunction's variables) or a constant.
struct Term {
  bool is_variable = false;
  std::uint32_t index = 0;  ///< variable index, or ConstantId

  static Term variable(std::uint32_t i) { return {true, i}; }
  static Term constant(ConstantId c) { return {false, c}; }
  friend bool operator==(const Term&, const Term&) = default;
  friend auto operator<=>(const Term&, const Term&) = default;
};

/// p(t1, ..., tn) with variables and constants.
struct AbstractAtom {
  PredicateId predicate = 0;
  std::vector<Term> arguments;

  friend bool operator==(const AbstractAtom&, const AbstractAtom&) = default;
  friend auto operator<=>(const AbstractAtom&, const AbstractAtom&) = default;
};

/// A conjunction of non-negated atoms over typed variables, implicitly existentially quantified.
/// Variable i has type variable_types[i] and ranges over the constants of exactly that type (the
/// most specific type of the constants it abstracts). Every variable occurs in some atom.
///
/// An abstract state sigma of an Abstraction is stored in canonical form (canonical_form()):
/// atoms in printing order, variables numbered 0, 1, ... as they are named X, Y, ...
struct AbstractState {
  std::vector<AbstractAtom> atoms;
  std::vector<TypeId> variable_types;

  std::size_t num_variables() const { return variable_types.size(); }
  friend bool operator==(const AbstractState&, const AbstractState&) = default;
};

/// An abstract action alpha (Section 3.1, 5.1): one action predicate whose arguments of abstracted
/// types are variables, the others ground. `goToDoorAppGoal(X)`. With fresh action variables (the
/// default) every such argument is its own variable, numbered 0, 1, ... by position. With linked
/// ones (ActionVariables::linked) a variable index below the number k of variables of the sigma it
/// is taken in is that sigma's variable (`goToDoor(Y)`), indices k, k+1, ... are fresh, and a
/// repeated constant repeats its variable.
struct AbstractAction {
  PredicateId predicate = 0;
  std::vector<Term> arguments;
  friend bool operator==(const AbstractAction&, const AbstractAction&) = default;
};

/// The name of variable i: X, Y, Z, W, V, U, then X1, X2, X3, ...
std::string variable_name(std::size_t i);

/// The paper's notation, atoms in stored order: `inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal`;
/// the empty conjunction prints as `⊤`. A variable whose type is not implied by the argument
/// positions it occupies (the most specific of their declared types) carries it at its first
/// occurrence, `clear(X:block)`, so that distinct abstract states never print alike.
std::string to_string(const AbstractState& state, const model::Vocabulary& vocabulary);
/// `goToDoorAppGoal(X)`, `move(X, table)`, `goToEmptyAppGoal`.
std::string to_string(const AbstractAction& action, const model::Vocabulary& vocabulary);

/// Parses the printed form back: atoms separated by `∧` (or `&`, `/\`), `⊤` for the empty
/// conjunction; a term starting with an upper-case letter or `_` is a variable, typed `X:type` or
/// by the most specific declared type of its positions. Only state predicates. The result is as
/// written (not canonical). Throws AbstractionError naming the unknown predicate, constant or
/// type, the wrong arity, the ill-typed argument or the syntax error.
AbstractState parse_abstract_state(std::string_view text, const model::Vocabulary& vocabulary);
/// The same for an action predicate: `move(X, table)`. Variables are renumbered by position (fresh
/// action variables: a linked alpha's link to its sigma is not in its text).
AbstractAction parse_abstract_action(std::string_view text, const model::Vocabulary& vocabulary);

/// The canonical form of a conjunction: the same conjunction up to a bijective, type-respecting
/// renaming of variables, with atoms and variables in a canonical order that depends only on the
/// names of predicates, constants and types (see docs/abstraction.md). Two conjunctions are
/// variants exactly when their canonical forms are equal. Duplicate atoms are merged.
/// Throws AbstractionError if the symmetric search exceeds its leaf limit (never seen in practice).
AbstractState canonical_form(const AbstractState& state, const model::Vocabulary& vocabulary);

/// The core of a conjunction under theta-subsumption (constants fixed, variables mapped to
/// variables of the same type or constants of exactly that type), in canonical form: the smallest
/// sub-conjunction it is theta-equivalent to. `seeDoor(Y) ∧ seeDoor(Z) ∧ appGoal(Y)` -> `seeDoor(X)
/// ∧ appGoal(X)`.
AbstractState core_of(const AbstractState& state, const model::Vocabulary& vocabulary);

/// True when the two conjunctions are variants (equal canonical forms).
bool are_variants(const AbstractState& a, const AbstractState& b,
                  const model::Vocabulary& vocabulary);

/// A theta-subsumption witness: theta[i] is the term of `to` that variable i of `from` maps to (a
/// variable of the same type or a constant of exactly that type), with from·theta ⊆ to; nullopt
/// when `from` does not theta-subsume `to`.
std::optional<std::vector<Term>> find_homomorphism(const AbstractState& from,
                                                   const AbstractState& to,
                                                   const model::Vocabulary& vocabulary);

}  // namespace rmdp::abstraction
