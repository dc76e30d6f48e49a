#pragma once
// The Spirit-free tree the grammar yields: a PPDDL text is a sequence of parenthesised lists of
// tokens and lists. The reader (reader.cpp) gives the tree its PPDDL meaning.

#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"
#include "source.hpp"

namespace rmdp::ppddl::detail {

/// A token (any run of characters other than blanks, parentheses and ';') or a list.
struct Node {
  bool is_list = false;
  std::string text;                   ///< a token's spelling
  dsl::ast::SourceLocation location;  ///< of the token, or of a list's '('
  dsl::ast::SourceLocation close;     ///< of a list's ')'
  std::vector<Node> children;         ///< a list's elements
};

/// The top-level lists of a text. Throws dsl::SyntaxError: "expected ')'", "expected '('" (a
/// token outside every list), "parentheses nested deeper than N" (at the offending '(').
std::vector<Node> parse_source(const Source& source);

}  // namespace rmdp::ppddl::detail
