#pragma once
// The PPDDL definitions as read (reader.cpp) from the S-expression tree, before lowering: a
// domain's types, constants, predicates and actions with their formula and effect trees, and a
// problem's objects, initial atoms, goal, goal reward and metric. Names keep their spelling (for
// messages) beside their key (lower case: PPDDL names are case-insensitive).

#include <optional>
#include <string>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"
#include "sexp.hpp"
#include "source.hpp"

namespace rmdp::ppddl::detail {

using dsl::ast::SourceLocation;

/// A name or a variable (key and spelling without the '?').
struct Name {
  std::string key;       ///< lower case
  std::string spelling;  ///< as written
  SourceLocation location;
};

/// The type of a typed-list element: none (PPDDL's `object`), a name, or (either t1 ... tn).
struct TypeRef {
  std::vector<Name> members;  ///< empty: object
  bool either = false;
  SourceLocation location;
};

/// One element of a typed list `a b - t`.
struct Typed {
  Name name;
  TypeRef type;
};

/// An argument of an atom: a variable `?x` or an object.
struct Term {
  bool variable = false;
  Name name;
};

struct Atom {
  Name predicate;
  std::vector<Term> arguments;
  SourceLocation location;
};

struct Formula {
  enum class Kind { atom, equal, conjunction, disjunction, negation, implication, exists, forall };
  Kind kind = Kind::atom;
  SourceLocation location;
  Atom atom;                      ///< atom
  std::vector<Term> terms;        ///< equal: the two sides
  std::vector<Formula> children;  ///< and, or: any number; not: 1; imply: 2; exists, forall: 1
  std::vector<Typed> variables;   ///< exists, forall
};

struct Effect {
  enum class Kind { add, del, conjunction, when, forall, probabilistic, reward };
  Kind kind = Kind::add;
  SourceLocation location;
  Atom atom;                                    ///< add, del
  std::vector<Effect> children;                 ///< and; when, forall: 1; probabilistic: branches
  std::vector<Formula> condition;               ///< when: 1
  std::vector<Typed> variables;                 ///< forall
  std::vector<dsl::ast::Number> probabilities;  ///< probabilistic: one per branch
  dsl::ast::Number amount;                      ///< reward: as written, decrease already negated
  bool total_cost = false;                      ///< reward: of (total-cost), not (reward)
};

struct Predicate {
  Name name;
  std::vector<Typed> parameters;
  SourceLocation location;
};

struct Action {
  Name name;
  std::vector<Typed> parameters;
  std::optional<Formula> precondition;
  std::optional<Effect> effect;
  SourceLocation location;
};

struct DomainDef {
  Name name;
  SourceLocation location;
  std::vector<Typed> types;
  std::vector<Typed> constants;
  std::vector<Predicate> predicates;
  std::vector<Name> functions;  ///< reward, total-cost
  std::vector<Action> actions;
};

struct Metric {
  bool maximize = true;
  bool total_cost = false;
  SourceLocation location;
};

struct ProblemDef {
  Name name;
  Name domain;
  SourceLocation location;
  std::vector<Typed> objects;
  std::vector<Atom> init;
  std::optional<Formula> goal;
  std::optional<dsl::ast::Number> goal_reward;
  SourceLocation goal_reward_location;
  std::optional<Metric> metric;
};

struct Definitions {
  std::vector<DomainDef> domains;
  std::vector<ProblemDef> problems;
};

/// Reads the definitions of one text's top-level lists into `out`. Throws dsl::SyntaxError.
void read(const std::vector<Node>& nodes, const Sources& sources, Definitions& out);

/// The lower-case form of a name.
std::string lower(const std::string& text);

}  // namespace rmdp::ppddl::detail
