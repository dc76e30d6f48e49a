#pragma once
// Spirit-free internals shared by the grammar TU (parser.cpp) and the driver (files.cpp): one
// source text with its line table, and the entry points of the grammar.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::dsl::detail {

/// One source text and its name, with the offsets of its line starts.
class Source {
 public:
  Source(std::string name, std::string text);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }

  /// The 1-based line and column of a byte offset (offset <= text().size()).
  ast::SourceLocation location(std::size_t offset) const;
  /// The text of a 1-based line, without its end of line ('\n' or "\r\n").
  std::string_view line_text(std::size_t line) const;

  /// Throws SyntaxError(message) at a byte offset.
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

/// Throws SyntaxError(message) at a location inside `source`.
[[noreturn]] void fail_at(const Source& source, const ast::SourceLocation& location,
                          const std::string& message);

/// Checks a range first..last; returns "" if valid, else the reason (for "invalid range ...").
std::string range_problem(const std::string& first, const std::string& last);

/// The grammar: a whole .rmdp text (includes unresolved). Throws SyntaxError.
ast::File parse_source(const Source& source);

/// The grammar: a facts file, i.e. `ground_atom ;` lines. Throws SyntaxError.
std::vector<ast::GroundAtom> parse_facts_source(const Source& source);

}  // namespace rmdp::dsl::detail
