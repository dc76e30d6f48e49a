#pragma once
// The lowering of one PPDDL domain and problem into the DSL's syntax tree (lowering.cpp), and
// what its parts share: the lowered names (Names) and the variables in scope (Scope), used by
// the formulas' translation into Prolog text (formulas.cpp).

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "model.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"
#include "source.hpp"

namespace rmdp::ppddl::detail {

/// A PPDDL name in the DSL: lower case, '-' as '_'.
std::string dsl_name(const std::string& key);

/// The lowered names of a domain and its problem, each DSL name claimed once (the DSL has one
/// name space for types, predicates, actions and constants).
class Names {
 public:
  explicit Names(const Sources& sources) : sources_(sources) {}

  struct Predicate {
    std::string name;
    std::vector<std::string> argument_types;  ///< DSL type names
    bool fluent = false;
  };

  const Sources& sources() const { return sources_; }
  [[noreturn]] void fail(const SourceLocation& at, const std::string& message) const {
    sources_.fail(at, message);
  }

  /// Claims the DSL name of a PPDDL name of kind `what` ("type", "predicate", ...); an error when
  /// another name lowers to it.
  std::string claim(const Name& name, const std::string& what);
  /// A DSL name for a generated type (an `either` union), unused so far: `base`, or base_2, ...
  std::string fresh(const std::string& base, const SourceLocation& at, const std::string& what);

  std::map<std::string, std::string> types;     ///< PPDDL key -> DSL name
  std::map<std::string, Predicate> predicates;  ///< PPDDL key -> lowered predicate
  std::map<std::string, std::string> objects;   ///< PPDDL key -> DSL constant
  /// `either` unions made so far: the member DSL names (sorted) -> the union's DSL name.
  std::map<std::vector<std::string>, std::string> unions;
  /// Every type's supertypes (DSL names), in declaration order.
  std::map<std::string, std::vector<std::string>> supertypes;
  std::vector<std::pair<std::string, SourceLocation>> type_order;  ///< DSL types, declared order

  /// The DSL type of a type reference: `object`, a declared type, or an `either` union (made on
  /// first use: a fresh type `either_t1_t2` with every member as its subtype).
  std::string type(const TypeRef& t);
  /// The lowered predicate of an atom; an error if it is undeclared or the arity differs.
  const Predicate& predicate(const Atom& atom) const;
  /// The DSL constant of an object; an error if it is undeclared.
  const std::string& object(const Name& name) const;

 private:
  const Sources& sources_;
  std::map<std::string, std::pair<std::string, SourceLocation>> claimed_;  ///< DSL name -> what
};

/// The variables in scope: their PPDDL keys and Prolog names, innermost last. A Prolog clause
/// shares a variable name between all its goals, so every binding made through one Scope gets a
/// name of its own, also after its quantifier has ended: `(exists (?x) (p ?x))` and a later
/// `(exists (?x) (q ?x))` must not be one variable.
class Scope {
 public:
  /// Binds `key` to a Prolog variable X_key (X_key_2, ... when that name was used before).
  std::string bind(const Name& variable);
  void pop(std::size_t count) { bound_.resize(bound_.size() - count); }
  std::size_t size() const { return bound_.size(); }
  /// The Prolog name of a variable in scope; nothing when it is not.
  const std::string* find(const std::string& key) const;

 private:
  std::vector<std::pair<std::string, std::string>> bound_;
  std::set<std::string> used_;
};

/// The Prolog text of a formula (docs/ppddl.md: and ',', or ';', not '\+', imply '(\+ A ; B)',
/// exists '(t(X), F)', forall 'forall(t(X), F)', = '=='). Checks predicates, objects, variables.
std::string prolog(const Formula& f, Names& names, Scope& scope);
/// The Prolog text of an atom.
std::string prolog(const Atom& a, Names& names, const Scope& scope);
/// The Prolog guard `t(X)` of a typed variable bound in scope (after Scope::bind).
std::string type_guard(const std::string& type, const std::string& variable);

/// A typed variable's guard: its Prolog variable and the goal `t(X)`.
struct Guard {
  std::string variable;
  std::string goal;
};

/// The Prolog text of the guards and then the formula `f` (none: true), with each guard moved to
/// right after the first of f's leading atoms that names its variable; the guards of variables
/// that no leading atom names come before f's first conjunct that is not an atom. f's leading
/// atoms are its conjuncts (through nested `and`s) up to the first that is not an atom.
///
/// The answers are those of the guards first: a PPDDL atom is a lookup of facts (of a fluent or
/// a static predicate), as a guard is, which binds its variables to objects or fails and never
/// raises an error, so a conjunction of them has the same solutions in any order; the goals whose
/// meaning depends on what is bound (`==`, `\+`, `forall`, `;`) still come after every guard.
/// Only the order of the solutions may differ, and the state query sorts its answers. So a
/// state's actions are found by looking up the fluents that bind their parameters instead of
/// trying every tuple of objects of the parameters' types.
std::string guarded(const std::vector<Guard>& guards, const Formula* f, Names& names, Scope& scope);
/// The DSL atom of an effect or initial atom (variables from scope, objects as constants).
dsl::ast::Atom dsl_atom(const Atom& a, Names& names, const Scope& scope);

/// Lowers the chosen domain and problem.
dsl::ast::File lower(const DomainDef& domain, const ProblemDef& problem, const Sources& sources,
                     const std::string& file_name, const LoweringSettings& settings);

}  // namespace rmdp::ppddl::detail
