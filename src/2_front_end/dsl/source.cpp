// Source texts, their line tables, and the formatting of SyntaxError.

#include <algorithm>
#include <string>
#include <utility>

#include "detail/source.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::dsl {

namespace {

// "FILE:LINE:COLUMN: error: MESSAGE\n  LINE\n  ^" with the caret under byte `column` of the line:
// the padding copies the line's tabs and counts one space per character (UTF-8 continuation
// bytes take no room), so that the caret lines up in a terminal. Control characters of the line
// are shown as '?': a NUL would end the message wherever it is printed as a C string.
std::string format(const ast::SourceLocation& location, const std::string& message,
                   std::string_view line) {
  std::string padding;
  const std::size_t before = location.column > 0 ? location.column - 1 : 0;
  for (std::size_t i = 0; i < before; ++i) {
    if (i >= line.size()) {
      padding.push_back(' ');
    } else if (line[i] == '\t') {
      padding.push_back('\t');
    } else if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) {
      padding.push_back(' ');
    }
  }
  std::string shown(line);
  for (char& c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\t') || byte == 0x7F) c = '?';
  }
  return location.file + ":" + std::to_string(location.line) + ":" +
         std::to_string(location.column) + ": error: " + message + "\n  " + shown + "\n  " +
         padding + "^";
}

}  // namespace

SyntaxError::SyntaxError(ast::SourceLocation location, std::string message,
                         std::string_view source_line)
    : Error(format(location, message, source_line)),
      location_(std::move(location)),
      message_(std::move(message)) {}

namespace detail {

Source::Source(std::string name, std::string text)
    : name_(std::move(name)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

ast::SourceLocation Source::location(std::size_t offset) const {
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

void Source::fail(std::size_t offset, const std::string& message) const {
  fail_at(*this, location(offset), message);
}

void fail_at(const Source& source, const ast::SourceLocation& location,
             const std::string& message) {
  throw SyntaxError(location, message, source.line_text(location.line));
}

}  // namespace detail
}  // namespace rmdp::dsl
