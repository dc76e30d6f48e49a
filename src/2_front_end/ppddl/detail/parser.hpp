#pragma once
// Declarations of the grammar's entry rules (definitions in parser_def.hpp, included only by
// src/2_front_end/ppddl/parser.cpp: the whole grammar is compiled in that one translation unit).

#include <boost/spirit/home/x3/nonterminal/rule.hpp>
#include <vector>

#include "ast.hpp"

namespace rmdp::ppddl::detail::parser {

namespace x3 = boost::spirit::x3;

struct file_class;
struct skipper_class;

/// A whole PPDDL text: { list }.
using file_type = x3::rule<file_class, std::vector<x3ast::List>>;
/// Blanks and `; ...` comments.
using skipper_type = x3::rule<skipper_class>;

file_type const& file();
skipper_type const& skipper();

}  // namespace rmdp::ppddl::detail::parser
