#pragma once
// The X3-facing tree of a PPDDL text (as the DSL's detail/ast.hpp): position_tagged nodes that the
// error handler's position cache maps back to their source range. parser.cpp converts it into the
// Spirit-free detail::Node tree of sexp.hpp.

#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>
#include <string>
#include <vector>

namespace rmdp::ppddl::detail::x3ast {

namespace x3 = boost::spirit::x3;

/// A token as written.
struct Token : x3::position_tagged {
  std::string text;
};

struct List;

/// A token or a parenthesised list.
struct Expr : x3::variant<Token, x3::forward_ast<List>> {
  using base_type::base_type;
  using base_type::operator=;
};

/// `( expr* )`; its position range covers both parentheses.
struct List : x3::position_tagged {
  std::vector<Expr> items;
};

}  // namespace rmdp::ppddl::detail::x3ast
