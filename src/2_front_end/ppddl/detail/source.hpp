#pragma once
// Spirit-free internals shared by the grammar TU (parser.cpp), the reader and the lowering: one
// source text with its line table, and the errors located in it.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::ppddl::detail {

/// One source text and its name, with the offsets of its line starts.
class Source {
 public:
  Source(std::string name, std::string text);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }

  /// The 1-based line and column of a byte offset (offset <= text().size()).
  dsl::ast::SourceLocation location(std::size_t offset) const;
  /// The text of a 1-based line, without its end of line ('\n' or "\r\n").
  std::string_view line_text(std::size_t line) const;

  /// Throws dsl::SyntaxError(message) at a location of this source.
  [[noreturn]] void fail(const dsl::ast::SourceLocation& location,
                         const std::string& message) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

/// The sources of one lowering (the domain's and the problem's), so that an error at any location
/// shows its source line.
class Sources {
 public:
  void add(const Source* source) { sources_.push_back(source); }
  /// Throws dsl::SyntaxError(message) at `location`, with the line of the source it names.
  [[noreturn]] void fail(const dsl::ast::SourceLocation& location,
                         const std::string& message) const;

 private:
  std::vector<const Source*> sources_;
};

}  // namespace rmdp::ppddl::detail
