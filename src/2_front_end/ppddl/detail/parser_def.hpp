#pragma once
// The grammar of PPDDL's concrete syntax in Spirit X3. Included only by
// src/2_front_end/ppddl/parser.cpp.
//
// PPDDL is written in S-expressions: the grammar reads parenthesised lists of tokens and lists,
// and the reader (reader.cpp) gives them their PPDDL meaning, reporting "expected ..." at the
// offending element as this grammar does at the offending byte. The grammar is recursive: every
// '(' goes through open_paren, which counts the open lists and throws TooDeep beyond the limit,
// so that no input can nest the parser (or the reader) deeper than ppddl::max_nesting.

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>
#include <string>

#include "ast.hpp"
#include "ast_adapted.hpp"
#include "config.hpp"
#include "parser.hpp"

namespace rmdp::ppddl::detail::parser {

namespace x3 = boost::spirit::x3;
namespace ascii = boost::spirit::x3::ascii;

/// '(' that opens one more list, or throws TooDeep at it when that would exceed the limit.
struct open_paren_parser : x3::parser<open_paren_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute&) const {
    Iterator i = first;
    x3::skip_over(i, last, context);
    if (i == last || *i != '(') return false;
    Nesting& nesting = x3::get<nesting_tag>(context).get();
    if (nesting.depth >= nesting.limit) throw TooDeep{i};
    ++nesting.depth;
    first = ++i;
    return true;
  }
};

/// ')' that closes the innermost open list.
struct close_paren_parser : x3::parser<close_paren_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename Iterator, typename Context, typename RContext, typename Attribute>
  bool parse(Iterator& first, Iterator const& last, Context const& context, RContext&,
             Attribute&) const {
    Iterator i = first;
    x3::skip_over(i, last, context);
    if (i == last || *i != ')') return false;
    Nesting& nesting = x3::get<nesting_tag>(context).get();
    if (nesting.depth > 0) --nesting.depth;
    first = ++i;
    return true;
  }
};

}  // namespace rmdp::ppddl::detail::parser

namespace boost::spirit::x3 {

template <>
struct get_info<rmdp::ppddl::detail::parser::open_paren_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::ppddl::detail::parser::open_paren_parser const&) const {
    return "'('";
  }
};

template <>
struct get_info<rmdp::ppddl::detail::parser::close_paren_parser> {
  using result_type = std::string;
  std::string operator()(rmdp::ppddl::detail::parser::close_paren_parser const&) const {
    return "')'";
  }
};

}  // namespace boost::spirit::x3

namespace rmdp::ppddl::detail::parser {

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
    }
    return x3::error_handler_result::fail;
  }
};

struct token_class : x3::annotate_on_success {};
struct list_class : x3::annotate_on_success {};
struct items_class;
struct expr_class;
struct file_class : error_handler_base {};
struct skipper_class {};

x3::rule<token_class, x3ast::Token> const token = "a name";
x3::rule<list_class, x3ast::List> const list = "'('";
x3::rule<items_class, std::vector<x3ast::Expr>> const items = "an element or ')'";
x3::rule<expr_class, x3ast::Expr> const expr = "'(' or a name";

file_type const file_rule = "'('";
skipper_type const skipper_rule = "blanks or comments";

/// Semantic action storing the matched range (of x3::raw) as the token's text, and tagging the
/// token with it (X3 does not annotate the attribute of a rule whose definition has an action).
auto const set_text = [](auto& ctx) {
  auto const& range = x3::_attr(ctx);
  auto& node = x3::_val(ctx);
  node.text.assign(range.begin(), range.end());
  x3::get<x3::error_handler_tag>(ctx).get().tag(node, range.begin(), range.end());
};

constexpr open_paren_parser open_paren{};
constexpr close_paren_parser close_paren{};

auto const token_def =
    x3::raw[x3::lexeme[+(x3::char_ - ascii::space - x3::lit('(') - x3::lit(')') - x3::lit(';'))]]
           [set_text];
auto const items_def = *expr;
auto const list_def = open_paren > items > close_paren;
auto const expr_def = list | token;
auto const skipper_rule_def = ascii::space | (x3::lit(';') >> *(x3::char_ - x3::eol));
auto const file_rule_def = *((!x3::eoi) > list);

BOOST_SPIRIT_DEFINE(token, list, items, expr, skipper_rule, file_rule)

file_type const& file() {
  return file_rule;
}
skipper_type const& skipper() {
  return skipper_rule;
}

}  // namespace rmdp::ppddl::detail::parser
