// Source texts, their line tables, and errors located in them.

#include "detail/source.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::ppddl::detail {

Source::Source(std::string name, std::string text)
    : name_(std::move(name)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

dsl::ast::SourceLocation Source::location(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto next = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line = static_cast<std::size_t>(next - line_starts_.begin());  // 1-based
  return {name_, line, offset - line_starts_[line - 1] + 1};
}

std::string_view Source::line_text(std::size_t line) const {
  if (line == 0 || line > line_starts_.size()) return {};
  const std::size_t begin = line_starts_[line - 1];
  std::size_t end = line < line_starts_.size() ? line_starts_[line] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

void Source::fail(const dsl::ast::SourceLocation& location, const std::string& message) const {
  throw dsl::SyntaxError(location, message, line_text(location.line));
}

void Sources::fail(const dsl::ast::SourceLocation& location, const std::string& message) const {
  for (const Source* source : sources_) {
    if (source->name() == location.file) source->fail(location, message);
  }
  throw dsl::SyntaxError(location, message, {});
}

}  // namespace rmdp::ppddl::detail
