#pragma once
// The X3-facing syntax tree (as in Spirit's rexpr_full example): every node is position_tagged so
// that the error handler's position cache maps it back to its source range. parser.cpp converts it
// into the public tree of rmdp/2_front_end/dsl/ast.hpp. Leaf nodes keep raw spellings; values
// (numbers, variable-or-constant) are decided during the conversion.

#include <boost/optional.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>
#include <string>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::dsl::detail::x3ast {

namespace x3 = boost::spirit::x3;

/// Any name-like token as written: identifier, variable, constant, term.
struct Ident : x3::position_tagged {
  std::string text;
};

/// A number or integer as written.
struct Number : x3::position_tagged {
  std::string text;
};

/// A string literal, escapes resolved.
struct String : x3::position_tagged {
  std::string value;
};

/// The inside of `{| ... |}`; its position range covers the delimiters too.
struct Prolog : x3::position_tagged {
  std::string text;
};

struct Domain : x3::position_tagged {
  Ident name;
};

struct Include : x3::position_tagged {
  String path;
};

struct TypeDecl : x3::position_tagged {
  Ident name;
  std::vector<Ident> supertypes;
};

struct ConstItem : x3::position_tagged {
  Ident first;
  boost::optional<Ident> last;
};

struct ConstGroup : x3::position_tagged {
  std::vector<ConstItem> items;
  Ident type;
};

struct Constants : x3::position_tagged {
  std::vector<ConstGroup> groups;
};

struct Signature : x3::position_tagged {
  Ident name;
  std::vector<Ident> argument_types;
};

struct PredDecl : x3::position_tagged {
  ast::PredicateKind kind = ast::PredicateKind::fluent;
  std::vector<Signature> signatures;
};

struct Observe : x3::position_tagged {
  std::vector<Ident> predicates;
};

struct GroundAtom : x3::position_tagged {
  Ident predicate;
  std::vector<Ident> arguments;
};

struct FactsBlock : x3::position_tagged {
  std::vector<GroundAtom> atoms;
};

struct FactsInclude : x3::position_tagged {
  String path;
};

struct KbBlock : x3::position_tagged {
  Prolog code;
};

struct KbInclude : x3::position_tagged {
  String path;
};

struct Constraint : x3::position_tagged {
  Ident name;
  Prolog goal;
};

struct Param : x3::position_tagged {
  Ident variable;
  Ident type;
};

struct Atom : x3::position_tagged {
  Ident predicate;
  std::vector<Ident> arguments;
};

/// One `add ...;` (add == true) or `del ...;` line of an outcome.
struct EffectLine : x3::position_tagged {
  bool add = true;
  std::vector<Atom> atoms;
};

/// `reward v;` inside an outcome.
struct RewardStmt : x3::position_tagged {
  Number value;
};

struct WhenStmt;
struct ForallStmt;
struct ProbStmt;

/// One statement of an effect block; the compound ones hold blocks of statements.
struct EffectStmt : x3::variant<EffectLine, RewardStmt, x3::forward_ast<WhenStmt>,
                                x3::forward_ast<ForallStmt>, x3::forward_ast<ProbStmt>> {
  using base_type::base_type;
  using base_type::operator=;
};

struct WhenStmt : x3::position_tagged {
  Prolog condition;
  std::vector<EffectStmt> effects;
};

struct ForallStmt : x3::position_tagged {
  std::vector<Param> variables;
  std::vector<EffectStmt> effects;
};

struct Branch : x3::position_tagged {
  Number probability;
  std::vector<EffectStmt> effects;
};

struct ProbStmt : x3::position_tagged {
  std::vector<Branch> branches;
};

struct Outcome : x3::position_tagged {
  Number probability;
  std::vector<EffectStmt> statements;
};

/// Either a list of outcomes or an `outcomes {| G |}` generator.
struct Effects : x3::variant<std::vector<Outcome>, Prolog> {
  using base_type::base_type;
  using base_type::operator=;
};

struct ActionDef : x3::position_tagged {
  Ident name;
  std::vector<Param> parameters;
  boost::optional<Prolog> precondition;
  Effects effects;
};

struct RewardWhen : x3::position_tagged {
  Number value;
  Prolog condition;
};

/// `reward v on pattern [when {| G |}];`: the pattern is an atom whose arguments may be
/// variables; without parentheses it matches every ground action of the predicate.
struct RewardOn : x3::position_tagged {
  Number value;
  Atom action;
  boost::optional<Prolog> condition;
};

/// `goal {| G |};` or (terminal == true) `terminal {| G |};`: one node, as the item variant can
/// hold no more alternatives.
struct Goal : x3::position_tagged {
  bool terminal = false;
  Prolog condition;
};

struct InitUniform : x3::position_tagged {
  std::vector<Atom> templates;
  boost::optional<Prolog> where;
};

struct WeightedState : x3::position_tagged {
  Number probability;
  std::vector<Atom> atoms;
};

struct InitExplicit : x3::position_tagged {
  std::vector<WeightedState> states;
};

struct Discount : x3::position_tagged {
  Number value;
};

struct Horizon : x3::position_tagged {
  Number value;
};

struct Parameter : x3::position_tagged {
  Ident name;
  Ident type;
  Ident default_value;
};

struct Item : x3::variant<Domain, Include, TypeDecl, Constants, PredDecl, Observe, FactsBlock,
                          FactsInclude, KbBlock, KbInclude, Constraint, ActionDef, RewardWhen,
                          RewardOn, Goal, InitUniform, InitExplicit, Discount, Horizon, Parameter> {
  using base_type::base_type;
  using base_type::operator=;
};

}  // namespace rmdp::dsl::detail::x3ast
