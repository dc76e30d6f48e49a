#include "prolog_text.hpp"

namespace rmdp::domain {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_alnum(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

// Walks the text keeping the location of the current byte (columns count bytes, as in the DSL).
class Cursor {
 public:
  explicit Cursor(const SourceText& text) : text_(text.text), at_(text.start) {}

  bool done() const { return i_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const {
    return i_ + ahead < text_.size() ? text_[i_ + ahead] : '\0';
  }
  char previous(std::size_t back = 1) const { return i_ >= back ? text_[i_ - back] : '\0'; }
  const SourceLocation& location() const { return at_; }
  void advance() {
    if (text_[i_] == '\n') {
      ++at_.line;
      at_.column = 1;
    } else {
      ++at_.column;
    }
    ++i_;
  }

 private:
  const std::string& text_;
  SourceLocation at_;
  std::size_t i_ = 0;
};

// The body of a quoted item after its opening quote: `''` (for the same quote) and `\c` escapes
// stay inside. Returns false at the end of the text.
bool skip_quoted(Cursor& c, char quote) {
  while (!c.done()) {
    const char x = c.peek();
    c.advance();
    if (x == '\\' && !c.done()) {
      c.advance();
    } else if (x == quote) {
      if (c.peek() != quote) return true;
      c.advance();
    }
  }
  return false;
}

const char* quoted_kind(char quote) {
  return quote == '\'' ? "quoted atom" : quote == '"' ? "string" : "back-quoted text";
}

}  // namespace

std::optional<PrologTextProblem> scan_prolog_text(const SourceText& text, std::size_t max_nesting) {
  Cursor c(text);
  std::size_t depth = 0;
  while (!c.done()) {
    const char x = c.peek();
    if (x == '%') {
      while (!c.done() && c.peek() != '\n') c.advance();
    } else if (x == '/' && c.peek(1) == '*') {
      const SourceLocation open = c.location();
      c.advance();
      c.advance();
      while (!c.done() && !(c.peek() == '*' && c.peek(1) == '/')) c.advance();
      if (c.done())
        return PrologTextProblem{open,
                                 "the Prolog comment opened here never ends: expected '*/' (Prolog "
                                 "comments do not nest)"};
      c.advance();
      c.advance();
    } else if (x == '\'' && is_digit(c.previous())) {
      // 0'c is a character code (0'' or 0''' a quote, 0'\n an escape); 16'ff a number in base 16.
      const bool character = c.previous() == '0' && !is_alnum(c.previous(2));
      c.advance();
      if (character && !c.done()) {
        if (c.peek() == '\\' || (c.peek() == '\'' && c.peek(1) == '\'')) c.advance();
        if (!c.done()) c.advance();
      }
    } else if (x == '\'' || x == '"' || x == '`') {
      const SourceLocation open = c.location();
      c.advance();
      if (!skip_quoted(c, x))
        return PrologTextProblem{open, std::string("the Prolog ") + quoted_kind(x) +
                                           " opened here never ends: expected a closing " + x};
    } else if (x == '(' || x == '[' || x == '{') {
      if (++depth > max_nesting)
        return PrologTextProblem{c.location(), "Prolog text nested more than " +
                                                   std::to_string(max_nesting) + " brackets deep"};
      c.advance();
    } else {
      if ((x == ')' || x == ']' || x == '}') && depth > 0) --depth;
      c.advance();
    }
  }
  return std::nullopt;
}

}  // namespace rmdp::domain
