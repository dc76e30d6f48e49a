#pragma once
// Public, Spirit-free syntax tree of an rmdp DSL file (`*.rmdp`, DSL grammar v1).
//
// The parser only checks syntax: names are not resolved, arities and types are not checked, and
// Prolog code is kept as raw text. Every node records where it starts in the source; a node's
// `location` is the position of its first token (for items: the leading keyword).
//
// Conventions:
//  - lines and columns are 1-based; a column counts bytes from the start of the line (a tab or a
//    multi-byte UTF-8 character counts as its number of bytes);
//  - a constant is a lower-case name or an unsigned digit string, kept exactly as written ("007");
//  - a range `c1..c184` is kept as one ConstantItem (first = c1, last = c184); the parser has
//    already checked that it is valid (see expand() for the rule), expand() lists its constants;
//  - `include "x.rmdp";` items are spliced in place by parse_file(); parse_text() (which never
//    touches the file system) leaves them as Include items, and leaves `facts include` /
//    `kb include` unresolved (no atoms, empty text).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rmdp::dsl::ast {

/// A position in a source file: file name as given to / derived by the parser, 1-based line,
/// column.
struct SourceLocation {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;

  friend bool operator==(const SourceLocation&, const SourceLocation&) = default;
};

/// Raw Prolog text: the inside of a `{| ... |}` block exactly as written (without the delimiters),
/// or the whole text of an included .pl file; `start` is the location of the text's first byte
/// (for a block: just after `{|`; for a file: {file, 1, 1}).
struct SourceText {
  std::string text;
  SourceLocation start;

  friend bool operator==(const SourceText&, const SourceText&) = default;
};

/// A name as written: a type, predicate, domain, constraint or parameter name, or a constant.
struct Identifier {
  std::string name;
  SourceLocation location;

  friend bool operator==(const Identifier&, const Identifier&) = default;
};

/// A decimal number (probability, reward, discount) with its original spelling ("-0.04", "1e-3").
/// Where the grammar takes an `amount` (outcome and branch probabilities, reward values) it may
/// instead name a number or count task parameter, `slip`, or its complement `1 - slip`: then
/// `parameter` is the name (and its location that of the number), `complement` tells the second
/// form, `spelling` is "slip" or "1 - slip", and the parser leaves `value` at 0; check() sets
/// `value` to the task's value (1 minus it for the complement) before anything reads it.
struct Number {
  double value = 0.0;
  std::string spelling;
  SourceLocation location;
  std::string parameter{};  ///< empty for a literal
  bool complement = false;  ///< `1 - parameter`

  bool is_parameter() const { return !parameter.empty(); }
  friend bool operator==(const Number&, const Number&) = default;
};

/// An argument of a (non-ground) atom: a Prolog variable (upper case or `_` first) or a constant.
struct Term {
  enum class Kind { variable, constant };
  Kind kind = Kind::constant;
  std::string text;
  SourceLocation location;

  bool is_variable() const { return kind == Kind::variable; }
  friend bool operator==(const Term&, const Term&) = default;
};

/// An atom p(t1, ..., tn) whose arguments may be variables (action effects, initial templates).
struct Atom {
  SourceLocation location;
  Identifier predicate;
  std::vector<Term> arguments;  ///< empty for a 0-ary atom written `p`

  friend bool operator==(const Atom&, const Atom&) = default;
};

/// A ground atom p(c1, ..., cn) of a `facts` item; every argument is a constant.
struct GroundAtom {
  SourceLocation location;
  Identifier predicate;
  std::vector<Identifier> arguments;

  friend bool operator==(const GroundAtom&, const GroundAtom&) = default;
};

/// `domain name;`
struct Domain {
  SourceLocation location;
  Identifier name;

  friend bool operator==(const Domain&, const Domain&) = default;
};

/// `include "path";` left unresolved by parse_text() (parse_file() replaces it by the file's
/// items).
struct Include {
  SourceLocation location;
  std::string path;              ///< the string literal, escapes resolved
  SourceLocation path_location;  ///< location of the string literal

  friend bool operator==(const Include&, const Include&) = default;
};

/// `type name [< supertype, ...];`
struct TypeDecl {
  SourceLocation location;
  Identifier name;
  std::vector<Identifier> supertypes;  ///< empty for a type without supertype

  friend bool operator==(const TypeDecl&, const TypeDecl&) = default;
};

/// One constant `c`, or a validated range `first..last` (`1..184`, `c1..c184`) of a ConstantGroup,
/// or a range whose last bound is a count task parameter, `c1..c{n}` (`1..{n}` for integers):
/// then `last_count` is the parameter's name (located at the name), `last` is unset, and the
/// parser has checked that the first bound ends in digits and that the prefixes agree; the
/// constants depend on the task (expand(item, count)).
struct ConstantItem {
  SourceLocation location;
  Identifier first;
  std::optional<Identifier> last;          ///< set for a range with a literal last bound
  std::optional<Identifier> last_count{};  ///< set for `first..prefix{n}`

  bool is_range() const { return last.has_value() || last_count.has_value(); }
  friend bool operator==(const ConstantItem&, const ConstantItem&) = default;
};

/// `c1, c2, c3..c9 : type;` inside `constants { ... }` (commas between items are optional).
struct ConstantGroup {
  SourceLocation location;
  std::vector<ConstantItem> items;
  Identifier type;

  friend bool operator==(const ConstantGroup&, const ConstantGroup&) = default;
};

/// `constants { group... }`
struct Constants {
  SourceLocation location;
  std::vector<ConstantGroup> groups;

  friend bool operator==(const Constants&, const Constants&) = default;
};

/// The keyword of a predicate declaration.
enum class PredicateKind { fluent, derived, static_, action };

/// `name[(type1, ..., typen)]` in a predicate declaration; no parentheses means 0-ary.
struct Signature {
  SourceLocation location;
  Identifier name;
  std::vector<Identifier> argument_types;

  friend bool operator==(const Signature&, const Signature&) = default;
};

/// `fluent|derived|static|action sig, sig, ...;`
struct PredicateDecl {
  SourceLocation location;
  PredicateKind kind = PredicateKind::fluent;
  std::vector<Signature> signatures;

  friend bool operator==(const PredicateDecl&, const PredicateDecl&) = default;
};

/// `observe p, q, ...;`
struct Observe {
  SourceLocation location;
  std::vector<Identifier> predicates;

  friend bool operator==(const Observe&, const Observe&) = default;
};

/// The `include "path"` of a `facts` or `kb` item and what parse_file() resolved it to.
struct IncludeRef {
  SourceLocation location;    ///< location of the string literal
  std::string path;           ///< as written (escapes resolved), relative to the including file
  std::string resolved_path;  ///< absolute, normalised; empty after parse_text()
  SourceText content;  ///< the file's text, content.start = {file, 1, 1}; empty after parse_text()

  friend bool operator==(const IncludeRef&, const IncludeRef&) = default;
};

/// `facts { atom; ... }` or `facts include "f";` (then `atoms` are those of the file, with
/// locations in that file, and `include` is set).
struct Facts {
  SourceLocation location;
  std::vector<GroundAtom> atoms;
  std::optional<IncludeRef> include;

  friend bool operator==(const Facts&, const Facts&) = default;
};

/// `kb {| clauses |}` or `kb include "f.pl";` (then `code` is a copy of include->content).
struct KnowledgeBase {
  SourceLocation location;
  SourceText code;
  std::optional<IncludeRef> include;

  friend bool operator==(const KnowledgeBase&, const KnowledgeBase&) = default;
};

/// `constraint name {| goal |}` — the goal must never succeed.
struct Constraint {
  SourceLocation location;
  Identifier name;
  SourceText goal;

  friend bool operator==(const Constraint&, const Constraint&) = default;
};

/// `Var : type` in an action's parameter list.
struct ActionParam {
  SourceLocation location;
  Identifier variable;
  Identifier type;

  friend bool operator==(const ActionParam&, const ActionParam&) = default;
};

struct Effect;

/// `add a, b;` inside a nested effect block.
struct AddEffect {
  SourceLocation location;
  std::vector<Atom> atoms;

  friend bool operator==(const AddEffect&, const AddEffect&) = default;
};

/// `del a, b;` inside a nested effect block.
struct DelEffect {
  SourceLocation location;
  std::vector<Atom> atoms;

  friend bool operator==(const DelEffect&, const DelEffect&) = default;
};

/// `reward v;`: R(s, a, s') += v for the transition whose effect holds this statement.
struct RewardEffect {
  SourceLocation location;
  Number value;

  friend bool operator==(const RewardEffect&, const RewardEffect&) = default;
};

/// `when {| C |} { effects }`: the effects apply when C holds in the state before the action.
struct WhenEffect {
  SourceLocation location;
  SourceText condition;
  std::vector<Effect> effects;

  friend bool operator==(const WhenEffect&, const WhenEffect&) = default;
};

/// `forall (X : t, ...) { effects }`: the effects for every binding of the variables to constants
/// of their types, together.
struct ForallEffect {
  SourceLocation location;
  std::vector<ActionParam> variables;
  std::vector<Effect> effects;

  friend bool operator==(const ForallEffect&, const ForallEffect&) = default;
};

/// `p { effects }` inside `probabilistic { ... }`.
struct ProbabilisticBranch {
  SourceLocation location;
  Number probability;
  std::vector<Effect> effects;

  friend bool operator==(const ProbabilisticBranch&, const ProbabilisticBranch&) = default;
};

/// `probabilistic { p1 { effects } p2 { effects } ... }`: one branch with its probability; with
/// probabilities summing below 1, nothing happens with the rest.
struct ProbabilisticEffect {
  SourceLocation location;
  std::vector<ProbabilisticBranch> branches;

  friend bool operator==(const ProbabilisticEffect&, const ProbabilisticEffect&) = default;
};

/// One statement of an effect block.
struct Effect {
  std::variant<AddEffect, DelEffect, RewardEffect, WhenEffect, ForallEffect, ProbabilisticEffect>
      node;

  friend bool operator==(const Effect&, const Effect&) = default;
};

/// `outcome p { add a, b; del c; ... }`: the atoms of all `add` lines, then of all `del` lines;
/// the outcome's other statements (`reward`, `when`, `forall`, `probabilistic`) in source order
/// in `effects`.
struct Outcome {
  SourceLocation location;
  Number probability;
  std::vector<Atom> add;
  std::vector<Atom> del;
  std::vector<Effect> effects;

  friend bool operator==(const Outcome&, const Outcome&) = default;
};

/// `action name(params) { [pre {| G |}] effects }`; exactly one of `outcomes` (non-empty) and
/// `outcome_generator` (`outcomes {| G |}`) is set.
struct Action {
  SourceLocation location;
  Identifier name;
  std::vector<ActionParam> parameters;
  std::optional<SourceText> precondition;
  std::vector<Outcome> outcomes;
  std::optional<SourceText> outcome_generator;
  /// Set only by a front end that places the parameters' type guards itself (the PPDDL
  /// lowering): the precondition with a guard `type(X)` for every parameter in it, compiled as
  /// it is instead of the guards followed by `precondition`, and with the same answers. The
  /// parser never sets it and the printer writes `precondition`.
  std::optional<SourceText> guarded_precondition;

  friend bool operator==(const Action&, const Action&) = default;
};

/// `reward v when {| G |};` (condition set, action unset): R(s) += v on entering a state where G
/// holds. `reward v on a;` or `reward v on a(t1, ..., tn) [when {| G |}];` (action set): R(s, a,
/// s')
/// += v for every ground action matching the pattern (an action written without arguments matches
/// all of its ground actions) in a state where G, if given, holds before the action.
struct Reward {
  SourceLocation location;
  Number value;
  std::optional<SourceText> condition;
  std::optional<Atom> action;

  friend bool operator==(const Reward&, const Reward&) = default;
};

/// `terminal {| G |};`: a state where G holds ends the episode without being a goal.
struct Terminal {
  SourceLocation location;
  SourceText condition;

  friend bool operator==(const Terminal&, const Terminal&) = default;
};

/// `goal {| G |};`
struct Goal {
  SourceLocation location;
  SourceText condition;

  friend bool operator==(const Goal&, const Goal&) = default;
};

/// `p : atom, ...;` inside `initial { ... }`; `atoms` may be empty (the empty state).
struct WeightedState {
  SourceLocation location;
  Number probability;
  std::vector<Atom> atoms;

  friend bool operator==(const WeightedState&, const WeightedState&) = default;
};

/// `initial uniform { templates } [where {| G |}];` (uniform == true: `templates`, `where`) or
/// `initial { p: atoms; ... }` (uniform == false: `states`).
struct Initial {
  SourceLocation location;
  bool uniform = false;
  std::vector<Atom> templates;
  std::optional<SourceText> where;
  std::vector<WeightedState> states;

  friend bool operator==(const Initial&, const Initial&) = default;
};

/// `discount v;`
struct Discount {
  SourceLocation location;
  Number value;

  friend bool operator==(const Discount&, const Discount&) = default;
};

/// `horizon n;` — an optionally signed decimal integer (the checker rejects n <= 0).
struct Horizon {
  SourceLocation location;
  std::int64_t value = 0;
  std::string spelling;

  friend bool operator==(const Horizon&, const Horizon&) = default;
};

/// `parameter name : type = default;` — a task parameter, given a value per task (a
/// TaskAssignment). `type` is a type name, or `number` (a real parameter) or `count` (an integer
/// from 0, usable as a range's last bound), which name these kinds here whatever types exist.
struct Parameter {
  SourceLocation location;
  Identifier name;
  Identifier type;
  Identifier default_value;  ///< as written: a constant, or a number ("0.25", "-1", "4")

  friend bool operator==(const Parameter&, const Parameter&) = default;
};

/// One top-level item, in source order.
using Item =
    std::variant<Domain, Include, TypeDecl, Constants, PredicateDecl, Observe, Facts, KnowledgeBase,
                 Constraint, Action, Reward, Terminal, Goal, Initial, Discount, Horizon, Parameter>;

/// A parsed file: its items in source order (with parse_file(): includes spliced in place).
struct File {
  std::string path;  ///< the file name given to the parser
  std::vector<Item> items;

  friend bool operator==(const File&, const File&) = default;
};

/// The location of an item (of its leading keyword).
const SourceLocation& location_of(const Item& item);

/// The keyword spelling of a predicate kind ("fluent", "derived", "static", "action").
const char* to_string(PredicateKind kind);

/// The constants of an item: {first} for a single constant, else every constant of the range.
/// A range's bounds share a prefix (the name without its trailing digits; empty for integers) and
/// end in digits with lower <= upper; if a bound has a leading zero both bounds must have the same
/// number of digits and the constants are zero-padded to it (`c01..c12` = c01, c02, ..., c12).
/// Throws rmdp::dsl::SyntaxError (at the item) for an invalid range, which the parser never yields.
std::vector<std::string> expand(const ConstantItem& item);

/// The constants of a range whose last bound is a count parameter (item.last_count set) for the
/// parameter's value `count`: first, ..., prefix + count, none when count is below the first
/// bound's number; zero-padded to the first bound's width when it has a leading zero. Throws
/// rmdp::dsl::SyntaxError (at the item) when `count` has more digits than that width, or the
/// range would hold more constants than a literal range may.
std::vector<std::string> expand(const ConstantItem& item, std::uint64_t count);

}  // namespace rmdp::dsl::ast
