#pragma once
// The grammar of the rmdp DSL (v1) in Spirit X3. Included only by src/2_front_end/dsl/parser.cpp.
//
// Error reporting: after a keyword (or any token that commits to a construct) the rest is parsed
// with `>`, so a mismatch throws x3::expectation_failure whose which() is the name of the expected
// rule or token ("a type name", "';'", "'{|'"). Every operand of `>` is therefore a named rule or a
// token()/keyword() parser, never an anonymous composite (whose X3 name is a mangled type name).
// The entry rules' on_error (error_handler_base) records the first failure; the driver formats it.

#include <algorithm>
#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>
#include <string>
#include <string_view>

#include "ast.hpp"
#include "ast_adapted.hpp"
#include "config.hpp"
#include "parser.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::dsl::detail::parser {

namespace x3 = boost::spirit::x3;
namespace ascii = boost::spirit::x3::ascii;

// ---------------------------------------------------------------------------------------------
// Primitive parsers with readable names in expectation failures
// ---------------------------------------------------------------------------------------------

inline bool is_identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

/// A fixed token (`;`, `{`, `..`) or, with whole_word, a keyword that must not be followed by an
/// identifier character (`outcome` does not match the start of `outcomes`). `expected` is the
/// name reported when it is missing after `>` (default: the spelling in single quotes).
struct token_parser : x3::parser<token_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  std::string_view spelling;
  std::string_view expected;
  bool whole_word = false;

  constexpr token_parser(std::string_view s, std::string_view e, bool w)
      : spelling(s), expected(e), whole_word(w) {}

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute&) const {
    Iterator i = first;
    x3::skip_over(i, last, context);
    for (char c : spelling) {
      if (i == last || *i != c) return false;
      ++i;
    }
    if (whole_word && i != last && is_identifier_char(*i)) return false;
    first = i;
    return true;
  }
};

constexpr token_parser token(std::string_view spelling, std::string_view expected = {}) {
  return {spelling, expected, false};
}
constexpr token_parser keyword(std::string_view word, std::string_view expected = {}) {
  return {word, expected, true};
}

/// Raw text between `open` and the first `close` (a Prolog block `{| ... |}`, a `/* */` comment);
/// the text in between goes to the attribute's `text` (an x3ast::Prolog; nothing in the skipper).
/// A missing `close` throws an expectation failure located at `open` (whose name is
/// `unterminated`) rather than at the end of the input.
struct delimited_parser : x3::parser<delimited_parser> {
  using attribute_type = x3ast::Prolog;

  std::string_view open;
  std::string_view close;
  std::string_view unterminated;

  constexpr delimited_parser(std::string_view o, std::string_view c, std::string_view u)
      : open(o), close(c), unterminated(u) {}

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute& attr) const {
    Iterator i = first;
    x3::skip_over(i, last, context);
    Iterator const start = i;
    for (char c : open) {
      if (i == last || *i != c) return false;
      ++i;
    }
    Iterator const end = std::search(i, last, close.begin(), close.end());
    if (end == last) {
      boost::throw_exception(x3::expectation_failure<Iterator>(start, std::string(unterminated)));
    }
    if constexpr (requires { attr.text; }) attr.text.assign(i, end);
    first = end + static_cast<std::ptrdiff_t>(close.size());
    return true;
  }
};

/// A string literal `"..."` with the escapes `\"` and `\\`; it may not span lines. The unescaped
/// value goes to the attribute's `value` (an x3ast::String). An unterminated string fails at its
/// opening quote, a bad escape at its backslash.
struct string_parser : x3::parser<string_parser> {
  using attribute_type = x3ast::String;

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute& attr) const {
    Iterator i = first;
    x3::skip_over(i, last, context);
    Iterator const start = i;
    if (i == last || *i != '"') return false;
    ++i;
    std::string value;
    for (;;) {
      if (i == last || *i == '\n' || *i == '\r') {
        boost::throw_exception(
            x3::expectation_failure<Iterator>(start, "'\"' to close the string opened here"));
      }
      if (*i == '"') break;
      if (*i == '\\') {
        Iterator const backslash = i;
        ++i;
        if (i == last || (*i != '"' && *i != '\\')) {
          boost::throw_exception(
              x3::expectation_failure<Iterator>(backslash, "an escape sequence \\\" or \\\\"));
        }
      }
      value.push_back(*i);
      ++i;
    }
    ++i;
    if constexpr (requires { attr.value; }) attr.value = std::move(value);
    first = i;
    return true;
  }
};

/// Zero-width parsers around a nested effect block: `enter_block` counts one more level in the
/// context's depth (depth_tag) and throws a limit_failure at the block beyond max_effect_nesting,
/// so that no input can nest the recursive effect rules deep enough to overflow the stack;
/// `leave_block` counts it back. An error ends the whole parse, so a failure between the two
/// leaves no count to undo.
struct enter_block_parser : x3::parser<enter_block_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute&) const {
    std::size_t& depth = x3::get<depth_tag>(context).get();
    if (depth >= max_effect_nesting) {
      Iterator i = first;
      x3::skip_over(i, last, context);
      boost::throw_exception(
          limit_failure(i, "effects nested deeper than " + std::to_string(max_effect_nesting)));
    }
    ++depth;
    return true;
  }
};

struct leave_block_parser : x3::parser<leave_block_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator&, Iterator const&, Context const& context, RContext&, Attribute&) const {
    --x3::get<depth_tag>(context).get();
    return true;
  }
};

}  // namespace rmdp::dsl::detail::parser

namespace boost::spirit::x3 {

template <>
struct get_info<rmdp::dsl::detail::parser::enter_block_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::dsl::detail::parser::enter_block_parser const&) const {
    return "a nested effect block";
  }
};

template <>
struct get_info<rmdp::dsl::detail::parser::leave_block_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::dsl::detail::parser::leave_block_parser const&) const {
    return "the end of a nested effect block";
  }
};

template <>
struct get_info<rmdp::dsl::detail::parser::token_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::dsl::detail::parser::token_parser const& p) const {
    if (!p.expected.empty()) return std::string(p.expected);
    return "'" + std::string(p.spelling) + "'";
  }
};

template <>
struct get_info<rmdp::dsl::detail::parser::delimited_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::dsl::detail::parser::delimited_parser const& p) const {
    return "'" + std::string(p.open) + "'";
  }
};

template <>
struct get_info<rmdp::dsl::detail::parser::string_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::dsl::detail::parser::string_parser const&) const {
    return "a string";
  }
};

}  // namespace boost::spirit::x3

namespace rmdp::dsl::detail::parser {

// ---------------------------------------------------------------------------------------------
// Error handling and annotation (as in rexpr_full)
// ---------------------------------------------------------------------------------------------

/// Records the first expectation failure (the driver turns it into a SyntaxError) and fails.
struct error_handler_base {
  template <typename Iterator, typename Exception, typename Context>
  x3::error_handler_result on_error(Iterator&, Iterator const&, Exception const& x,
                                    Context const& context) {
    Failure& failure = x3::get<failure_tag>(context).get();
    if (!failure.failed) {
      failure.failed = true;
      failure.where = x.where();
      failure.which = x.which();
      failure.is_message = dynamic_cast<const limit_failure*>(&x) != nullptr;
    }
    return x3::error_handler_result::fail;
  }
};

// Rule ids: annotate_on_success tags each position_tagged attribute with its source range.
#define RMDP_DSL_RULE_ID(id) \
  struct id : x3::annotate_on_success {}
RMDP_DSL_RULE_ID(identifier_class);
RMDP_DSL_RULE_ID(type_name_class);
RMDP_DSL_RULE_ID(predicate_name_class);
RMDP_DSL_RULE_ID(constant_class);
RMDP_DSL_RULE_ID(variable_class);
RMDP_DSL_RULE_ID(term_class);
RMDP_DSL_RULE_ID(number_class);
RMDP_DSL_RULE_ID(amount_class);
RMDP_DSL_RULE_ID(range_bound_class);
RMDP_DSL_RULE_ID(parameter_value_class);
RMDP_DSL_RULE_ID(integer_class);
RMDP_DSL_RULE_ID(string_class);
RMDP_DSL_RULE_ID(prolog_class);
RMDP_DSL_RULE_ID(kb_code_class);
RMDP_DSL_RULE_ID(domain_class);
RMDP_DSL_RULE_ID(include_class);
RMDP_DSL_RULE_ID(type_decl_class);
RMDP_DSL_RULE_ID(const_item_class);
RMDP_DSL_RULE_ID(const_group_class);
RMDP_DSL_RULE_ID(constants_class);
RMDP_DSL_RULE_ID(signature_class);
RMDP_DSL_RULE_ID(pred_decl_class);
RMDP_DSL_RULE_ID(observe_class);
RMDP_DSL_RULE_ID(ground_atom_class);
RMDP_DSL_RULE_ID(facts_block_class);
RMDP_DSL_RULE_ID(facts_include_class);
RMDP_DSL_RULE_ID(kb_block_class);
RMDP_DSL_RULE_ID(kb_include_class);
RMDP_DSL_RULE_ID(constraint_class);
RMDP_DSL_RULE_ID(param_class);
RMDP_DSL_RULE_ID(atom_class);
RMDP_DSL_RULE_ID(effect_line_class);
RMDP_DSL_RULE_ID(reward_stmt_class);
RMDP_DSL_RULE_ID(when_stmt_class);
RMDP_DSL_RULE_ID(forall_stmt_class);
RMDP_DSL_RULE_ID(branch_class);
RMDP_DSL_RULE_ID(prob_stmt_class);
RMDP_DSL_RULE_ID(outcome_class);
RMDP_DSL_RULE_ID(effects_class);
RMDP_DSL_RULE_ID(action_def_class);
RMDP_DSL_RULE_ID(reward_when_class);
RMDP_DSL_RULE_ID(reward_on_class);
RMDP_DSL_RULE_ID(action_pattern_class);
RMDP_DSL_RULE_ID(terminal_class);
RMDP_DSL_RULE_ID(goal_class);
RMDP_DSL_RULE_ID(init_uniform_class);
RMDP_DSL_RULE_ID(weighted_state_class);
RMDP_DSL_RULE_ID(init_explicit_class);
RMDP_DSL_RULE_ID(discount_class);
RMDP_DSL_RULE_ID(horizon_class);
RMDP_DSL_RULE_ID(parameter_class);
RMDP_DSL_RULE_ID(item_class);
#undef RMDP_DSL_RULE_ID
// Lists (plain vectors, nothing to annotate).
struct type_names_class;
struct signatures_class;
struct const_items_class;
struct constant_list_class;
struct predicate_names_class;
struct params_class;
struct terms_class;
struct atoms_class;
struct const_groups_class;
struct fact_lines_class;
struct weighted_states_class;
struct effect_stmt_class;
struct effect_stmts_class;
struct branches_class;

struct file_class : error_handler_base {};
struct facts_file_class : error_handler_base {};
struct skipper_class {};

// ---------------------------------------------------------------------------------------------
// Rules; the string is the name reported as "expected <name>"
// ---------------------------------------------------------------------------------------------

x3::rule<identifier_class, x3ast::Ident> const identifier = "a name";
x3::rule<type_name_class, x3ast::Ident> const type_name = "a type name";
x3::rule<predicate_name_class, x3ast::Ident> const predicate_name = "a predicate name";
x3::rule<constant_class, x3ast::Ident> const constant = "a constant";
x3::rule<variable_class, x3ast::Ident> const variable = "a variable";
x3::rule<term_class, x3ast::Ident> const term = "a variable or a constant";
x3::rule<number_class, x3ast::Number> const number = "a number";
x3::rule<amount_class, x3ast::Number> const amount = "a number or a numeric parameter";
x3::rule<range_bound_class, x3ast::Ident> const range_bound = "a constant";
x3::rule<parameter_value_class, x3ast::Ident> const parameter_value = "a constant or a number";
x3::rule<integer_class, x3ast::Number> const integer = "an integer";
x3::rule<string_class, x3ast::String> const string_literal = "a string";
x3::rule<prolog_class, x3ast::Prolog> const prolog = "'{|'";
x3::rule<kb_code_class, x3ast::Prolog> const kb_code = "'{|' or 'include'";

x3::rule<type_names_class, std::vector<x3ast::Ident>> const type_names = "a type name";
x3::rule<signatures_class, std::vector<x3ast::Signature>> const signatures = "a predicate name";
x3::rule<const_items_class, std::vector<x3ast::ConstItem>> const const_items = "a constant";
x3::rule<constant_list_class, std::vector<x3ast::Ident>> const constant_list = "a constant";
x3::rule<predicate_names_class, std::vector<x3ast::Ident>> const predicate_names =
    "a predicate name";
x3::rule<params_class, std::vector<x3ast::Param>> const params = "a variable";
x3::rule<terms_class, std::vector<x3ast::Ident>> const terms = "a variable or a constant";
x3::rule<atoms_class, std::vector<x3ast::Atom>> const atoms = "an atom";
x3::rule<const_groups_class, std::vector<x3ast::ConstGroup>> const const_groups = "a constant";
x3::rule<fact_lines_class, std::vector<x3ast::GroundAtom>> const fact_lines = "a ground atom";
x3::rule<weighted_states_class, std::vector<x3ast::WeightedState>> const weighted_states =
    "a probability";

x3::rule<domain_class, x3ast::Domain> const domain = "'domain'";
x3::rule<include_class, x3ast::Include> const include = "'include'";
x3::rule<type_decl_class, x3ast::TypeDecl> const type_decl = "'type'";
x3::rule<const_item_class, x3ast::ConstItem> const const_item = "a constant";
x3::rule<const_group_class, x3ast::ConstGroup> const const_group = "a constant";
x3::rule<constants_class, x3ast::Constants> const constants = "'constants'";
x3::rule<signature_class, x3ast::Signature> const signature = "a predicate name";
x3::rule<pred_decl_class, x3ast::PredDecl> const pred_decl = "a predicate declaration";
x3::rule<observe_class, x3ast::Observe> const observe = "'observe'";
x3::rule<ground_atom_class, x3ast::GroundAtom> const ground_atom = "a ground atom";
x3::rule<facts_block_class, x3ast::FactsBlock> const facts_block = "'facts'";
x3::rule<facts_include_class, x3ast::FactsInclude> const facts_include = "'facts'";
x3::rule<kb_block_class, x3ast::KbBlock> const kb_block = "'kb'";
x3::rule<kb_include_class, x3ast::KbInclude> const kb_include = "'kb'";
x3::rule<constraint_class, x3ast::Constraint> const constraint = "'constraint'";
x3::rule<param_class, x3ast::Param> const param = "a variable";
x3::rule<atom_class, x3ast::Atom> const atom = "an atom";
x3::rule<effect_line_class, x3ast::EffectLine> const effect_line = "'add' or 'del'";
x3::rule<effect_stmt_class, x3ast::EffectStmt> const effect_stmt = "an effect";
x3::rule<effect_stmts_class, std::vector<x3ast::EffectStmt>> const effect_stmts = "an effect";
x3::rule<reward_stmt_class, x3ast::RewardStmt> const reward_stmt = "'reward'";
x3::rule<when_stmt_class, x3ast::WhenStmt> const when_stmt = "'when'";
x3::rule<forall_stmt_class, x3ast::ForallStmt> const forall_stmt = "'forall'";
x3::rule<branch_class, x3ast::Branch> const branch = "a probability";
x3::rule<branches_class, std::vector<x3ast::Branch>> const branches = "a probability";
x3::rule<prob_stmt_class, x3ast::ProbStmt> const prob_stmt = "'probabilistic'";
x3::rule<outcome_class, x3ast::Outcome> const outcome = "'outcome'";
x3::rule<effects_class, x3ast::Effects> const effects = "'outcome' or 'outcomes'";
x3::rule<action_def_class, x3ast::ActionDef> const action_def = "'action'";
x3::rule<reward_when_class, x3ast::RewardWhen> const reward_when = "'reward'";
x3::rule<reward_on_class, x3ast::RewardOn> const reward_on = "'reward'";
x3::rule<action_pattern_class, x3ast::Atom> const action_pattern = "an action name";
x3::rule<terminal_class, x3ast::Goal> const terminal = "'terminal'";
x3::rule<goal_class, x3ast::Goal> const goal = "'goal'";
x3::rule<init_uniform_class, x3ast::InitUniform> const init_uniform = "'initial'";
x3::rule<weighted_state_class, x3ast::WeightedState> const weighted_state = "a probability";
x3::rule<init_explicit_class, x3ast::InitExplicit> const init_explicit = "'initial'";
x3::rule<discount_class, x3ast::Discount> const discount = "'discount'";
x3::rule<horizon_class, x3ast::Horizon> const horizon = "'horizon'";
x3::rule<parameter_class, x3ast::Parameter> const parameter = "'parameter'";
x3::rule<item_class, x3ast::Item> const item =
    "an item keyword (domain, include, type, constants, fluent, derived, static, action, "
    "observe, facts, kb, constraint, reward, terminal, goal, initial, discount, horizon, "
    "parameter)";

file_type const file_rule = "a file";
facts_file_type const facts_file_rule = "a facts file";
skipper_type const skipper_rule = "blanks or comments";

// ---------------------------------------------------------------------------------------------
// Lexical level
// ---------------------------------------------------------------------------------------------

/// Semantic action storing the matched range (of x3::raw) as the node's text, and tagging the
/// node with it (X3 does not annotate the attribute of a rule whose definition has an action).
auto const set_text = [](auto& ctx) {
  auto const& range = x3::_attr(ctx);
  auto& node = x3::_val(ctx);
  node.text.assign(range.begin(), range.end());
  x3::get<x3::error_handler_tag>(ctx).get().tag(node, range.begin(), range.end());
};

auto const word_end = !(ascii::alnum | x3::lit('_'));
auto const name_chars = x3::lexeme[(ascii::alpha | x3::lit('_')) >> *(ascii::alnum | x3::lit('_'))];
auto const digits = x3::lexeme[+ascii::digit >> word_end];
auto const sign = x3::lit('+') | x3::lit('-');

constexpr delimited_parser prolog_block{"{|", "|}", "'|}' to close the Prolog block opened here"};
constexpr delimited_parser block_comment{"/*", "*/", "'*/' to close the comment opened here"};

auto const identifier_def = x3::raw[name_chars][set_text];
auto const type_name_def = x3::raw[name_chars][set_text];
auto const predicate_name_def = x3::raw[name_chars][set_text];
auto const constant_def =
    x3::raw[x3::lexeme[ascii::lower >> *(ascii::alnum | x3::lit('_'))] | digits][set_text];
auto const variable_def =
    x3::raw[x3::lexeme[(ascii::upper | x3::lit('_')) >> *(ascii::alnum | x3::lit('_'))]][set_text];
auto const term_def = x3::raw[name_chars | digits][set_text];
auto const number_chars = x3::lexeme[-sign >> +ascii::digit >> -(x3::lit('.') >> +ascii::digit) >>
                                     -((x3::lit('e') | x3::lit('E')) >> -sign >> +ascii::digit) >>
                                     !(ascii::alnum | x3::lit('_') | x3::lit('.'))];
auto const number_def = x3::raw[number_chars][set_text];
// A number, a numeric task parameter `slip`, or `1 - slip` (the converter checks the 1). The
// keywords that may follow or replace an amount are not parameter names: `reward when` and a
// statement after a `probabilistic` branch stay errors.
auto const parameter_name =
    !(keyword("when") | keyword("on") | keyword("add") | keyword("del") | keyword("reward") |
      keyword("forall") | keyword("probabilistic") | keyword("outcome") | keyword("outcomes")) >>
    x3::lexeme[(ascii::alpha | x3::lit('_')) >> *(ascii::alnum | x3::lit('_'))];
auto const amount_def = x3::raw[(number_chars >> x3::lit('-') >> parameter_name) | number_chars |
                                parameter_name][set_text];
// The last bound of a range: a constant, or `prefix{n}` with a count parameter n.
auto const range_bound_def =
    x3::raw[x3::lexeme[*(ascii::alnum | x3::lit('_')) >> x3::lit('{') >> name_chars >>
                       x3::lit('}')] |
            x3::lexeme[ascii::lower >> *(ascii::alnum | x3::lit('_'))] | digits][set_text];
auto const parameter_value_def =
    x3::raw[number_chars | x3::lexeme[ascii::lower >> *(ascii::alnum | x3::lit('_'))]][set_text];
auto const integer_def =
    x3::raw[x3::lexeme[-sign >> +ascii::digit >> !(ascii::alnum | x3::lit('_') | x3::lit('.'))]]
           [set_text];
auto const string_literal_def = string_parser{};
auto const prolog_def = prolog_block;
auto const kb_code_def = prolog_block;

auto const skipper_rule_def =
    ascii::space | (x3::lit("//") >> *(x3::char_ - x3::eol)) | block_comment;

BOOST_SPIRIT_DEFINE(amount, range_bound, parameter_value)
BOOST_SPIRIT_DEFINE(identifier, type_name, predicate_name, constant, variable, term, number,
                    integer, string_literal, prolog, kb_code, skipper_rule)

// ---------------------------------------------------------------------------------------------
// Lists: `x { , x }`; after a comma the next element is required
// ---------------------------------------------------------------------------------------------

auto const type_names_def = type_name >> *(x3::lit(',') > type_name);
auto const signatures_def = signature >> *(x3::lit(',') > signature);
auto const const_items_def = const_item >> *((x3::lit(',') > const_item) | const_item);
auto const constant_list_def = constant >> *(x3::lit(',') > constant);
auto const predicate_names_def = predicate_name >> *(x3::lit(',') > predicate_name);
auto const params_def = param >> *(x3::lit(',') > param);
auto const terms_def = term >> *(x3::lit(',') > term);
auto const atoms_def = atom >> *(x3::lit(',') > atom);
// Possibly empty lists (own rules: X3 cannot parse a kleene directly into a one-member struct).
auto const const_groups_def = *const_group;
auto const fact_lines_def = *(ground_atom > token(";"));
auto const weighted_states_def = *weighted_state;

BOOST_SPIRIT_DEFINE(type_names, signatures, const_items, constant_list, predicate_names, params,
                    terms, atoms, const_groups, fact_lines, weighted_states)

// ---------------------------------------------------------------------------------------------
// Items
// ---------------------------------------------------------------------------------------------

auto const domain_def = keyword("domain") > identifier > token(";");
auto const include_def = keyword("include") > string_literal > token(";");
auto const type_decl_def = keyword("type") > type_name > -(x3::lit('<') > type_names) >
                           token(";", "'<' or ';'");

auto const const_item_def = constant >> -(x3::lit("..") > range_bound);
auto const const_group_def = const_items > token(":") > type_name > token(";");
auto const constants_def = keyword("constants") > token("{") > const_groups >
                           token("}", "a constant or '}'");

auto const pred_kind = (keyword("fluent") >> x3::attr(ast::PredicateKind::fluent)) |
                       (keyword("derived") >> x3::attr(ast::PredicateKind::derived)) |
                       (keyword("static") >> x3::attr(ast::PredicateKind::static_)) |
                       (keyword("action") >> x3::attr(ast::PredicateKind::action));
auto const signature_def = predicate_name >>
                           -(x3::lit('(') > type_names > token(")", "',' or ')'"));
auto const pred_decl_def = pred_kind > signatures > token(";", "',' or ';'");

auto const observe_def = keyword("observe") > predicate_names > token(";", "',' or ';'");

auto const ground_atom_def = predicate_name >>
                             -(x3::lit('(') > constant_list > token(")", "',' or ')'"));
auto const facts_block_def = keyword("facts") >> x3::lit('{') > fact_lines >
                             token("}", "a ground atom or '}'");
auto const facts_include_def = keyword("facts") >
                               keyword("include", "'{' or 'include'") > string_literal > token(";");

auto const kb_include_def = keyword("kb") >> keyword("include") > string_literal > token(";");
auto const kb_block_def = keyword("kb") > kb_code > -x3::lit(';');

auto const constraint_def = keyword("constraint") > identifier > prolog > -x3::lit(';');

auto const param_def = variable > token(":") > type_name;
auto const atom_def = predicate_name >> -(x3::lit('(') > terms > token(")", "',' or ')'"));
auto const effect_line_def = ((keyword("add") >> x3::attr(true)) |
                              (keyword("del") >> x3::attr(false))) > atoms >
                             token(";", "',' or ';'");
// Effect blocks nest (`when`, `forall`, `probabilistic` hold blocks of statements): the only
// recursive rules of the grammar, bounded by enter_block / leave_block.
constexpr enter_block_parser enter_block{};
constexpr leave_block_parser leave_block{};
constexpr std::string_view statement_or_close =
    "'add', 'del', 'reward', 'when', 'forall', 'probabilistic' or '}'";
auto const effect_stmt_def = effect_line | reward_stmt | when_stmt | forall_stmt | prob_stmt;
auto const effect_stmts_def = *effect_stmt;
auto const reward_stmt_def = keyword("reward") > amount > token(";");
auto const when_stmt_def = keyword("when") > prolog > enter_block >
                           token("{", "'{' after the condition of 'when'") > effect_stmts >
                           token("}", statement_or_close) > leave_block;
auto const forall_stmt_def = keyword("forall") > token("(") > params >
                             token(")", "',' or ')'") > enter_block >
                             token("{", "'{' after the variables of 'forall'") > effect_stmts >
                             token("}", statement_or_close) > leave_block;
auto const branch_def = amount > enter_block >
                        token("{", "'{' after the branch probability") > effect_stmts >
                        token("}", statement_or_close) > leave_block;
auto const branches_def = +branch;
auto const prob_stmt_def = keyword("probabilistic") > token("{") > branches >
                           token("}", "a probability or '}'");
auto const outcome_def = keyword("outcome") > amount > token("{") > effect_stmts >
                         token("}", statement_or_close);
auto const effects_def = +outcome | (keyword("outcomes") > prolog > -x3::lit(';'));
// `action` starts both a definition and a declaration of action predicates: it is a definition
// when the name is followed by `{` or by `( X :`.
auto const action_guard =
    &(name_chars >> (x3::lit('{') | (x3::lit('(') >> name_chars >> x3::lit(':'))));
auto const action_def_def = keyword("action") >> action_guard > predicate_name >
                            -(x3::lit('(') > params > token(")", "',' or ')'")) > token("{") >
                            -(keyword("pre") > prolog > -x3::lit(';')) > effects > token("}");

auto const reward_when_def = keyword("reward") >> amount >> keyword("when") > prolog > token(";");
// `reward v on move;` pays on every ground action of move; `reward v on move(c2, Y) when {| G |};`
// on those matching the pattern in a state where G holds (the pattern's variables bound).
auto const action_pattern_def = predicate_name >>
                                -(x3::lit('(') > terms > token(")", "',' or ')'"));
auto const reward_on_def = keyword("reward") > amount >
                           keyword("on", "'when' or 'on'") > action_pattern >
                           -(keyword("when") > prolog) > token(";", "'when' or ';'");
auto const terminal_def = keyword("terminal") >> x3::attr(true) > prolog > token(";");

auto const goal_def = keyword("goal") >> x3::attr(false) > prolog > token(";");

auto const init_uniform_def = keyword("initial") >> keyword("uniform") > token("{") > atoms >
                              token("}", "',' or '}'") > -(keyword("where") > prolog) >
                              token(";", "'where' or ';'");
auto const weighted_state_def = number > token(":") > -atoms > token(";", "',' or ';'");
auto const init_explicit_def = keyword("initial") > token("{", "'uniform' or '{'") > weighted_states
                               > token("}", "a probability or '}'");

auto const discount_def = keyword("discount") > number > token(";");
auto const horizon_def = keyword("horizon") > integer > token(";");
auto const parameter_def = keyword("parameter") > identifier > token(":") > type_name >
                           token("=") > parameter_value > token(";");

auto const item_def = domain | include | type_decl | constants | action_def | pred_decl | observe |
                      facts_block | facts_include | kb_include | kb_block | constraint |
                      reward_when | reward_on | terminal | goal | init_uniform | init_explicit |
                      discount | horizon | parameter;

BOOST_SPIRIT_DEFINE(domain, include, type_decl, const_item, const_group, constants, signature,
                    pred_decl, observe, ground_atom, facts_block, facts_include, kb_include,
                    kb_block, constraint, param, atom, effect_line, outcome, effects, action_def)
BOOST_SPIRIT_DEFINE(effect_stmt, effect_stmts, reward_stmt, when_stmt, forall_stmt, branch,
                    branches, prob_stmt)
BOOST_SPIRIT_DEFINE(reward_when, reward_on, action_pattern, terminal, goal, init_uniform,
                    weighted_state, init_explicit, discount, horizon, parameter, item)

// ---------------------------------------------------------------------------------------------
// Entry rules
// ---------------------------------------------------------------------------------------------

auto const file_rule_def = *((!x3::eoi) > item);
auto const facts_file_rule_def = *((!x3::eoi) > ground_atom > token(";"));

BOOST_SPIRIT_DEFINE(file_rule, facts_file_rule)

file_type const& file() {
  return file_rule;
}
facts_file_type const& facts_file() {
  return facts_file_rule;
}
skipper_type const& skipper() {
  return skipper_rule;
}

}  // namespace rmdp::dsl::detail::parser
