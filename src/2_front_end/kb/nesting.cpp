// The nesting limit of knowledge-base text and terms.  See nesting.hpp.
#include "nesting.hpp"

#include <cstddef>
#include <cstring>
#include <vector>

#include "diagnostics.hpp"

namespace rmdp::kb::detail {
namespace {

bool alnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// One pass of bracket_excess over the text.  Each skip_* starts at the
// first character of its item and leaves `i` on its last one.
class BracketScanner {
 public:
  explicit BracketScanner(std::string_view text) : text_(text), n_(text.size()) {}

  std::optional<TextPosition> run() {
    for (i_ = 0; i_ < n_; ++i_) {
      const char c = text_[i_];
      if (c == '\n') {
        newline();
      } else if (c == '%') {
        while (i_ + 1 < n_ && text_[i_ + 1] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < n_ && text_[i_ + 1] == '*') {
        skip_block_comment();
      } else if (c == '0' && i_ + 1 < n_ && text_[i_ + 1] == '\'' &&
                 (i_ == 0 || !alnum(text_[i_ - 1]))) {
        skip_character_code();
      } else if (c == '\'' || c == '"' || c == '`') {
        skip_quoted(c);
      } else if (c == '(' || c == '[' || c == '{') {
        if (++depth_ > kMaxNesting)
          return TextPosition{line_, static_cast<int>(i_ - line_start_) + 1};
      } else if (c == ')' || c == ']' || c == '}') {
        if (depth_ > 0) --depth_;
      } else if (clause_end()) {
        depth_ = 0;
      }
    }
    return std::nullopt;
  }

 private:
  void newline() {
    ++line_;
    line_start_ = i_ + 1;
  }

  void skip_block_comment() {
    for (i_ += 2; i_ + 1 < n_ && !(text_[i_] == '*' && text_[i_ + 1] == '/'); ++i_)
      if (text_[i_] == '\n') newline();
    ++i_;
  }

  void skip_character_code() {
    i_ += 2;  // now at the character of 0'c
    if (i_ < n_ && text_[i_] == '\\')
      ++i_;  // an escape such as 0'\n: skip the escaped character too
    else if (i_ + 1 < n_ && text_[i_] == '\'' && text_[i_ + 1] == '\'')
      ++i_;  // the quote written twice
    if (i_ < n_ && text_[i_] == '\n') newline();
  }

  void skip_quoted(char quote) {
    for (++i_; i_ < n_; ++i_) {
      if (text_[i_] == '\\') {
        ++i_;
        if (i_ < n_ && text_[i_] == '\n') newline();
      } else if (text_[i_] == quote) {
        if (i_ + 1 < n_ && text_[i_ + 1] == quote)
          ++i_;  // doubled quote
        else
          break;
      } else if (text_[i_] == '\n') {
        newline();
      }
    }
  }

  // A '.' followed by white space, a comment or the end, and not part of a symbol atom.
  [[nodiscard]] bool clause_end() const {
    return text_[i_] == '.' && (i_ + 1 == n_ || space(text_[i_ + 1]) || text_[i_ + 1] == '%') &&
           (i_ == 0 || std::strchr("#$&*+-./:<=>?@^~\\", text_[i_ - 1]) == nullptr);
  }

  std::string_view text_;
  std::size_t n_;
  std::size_t i_ = 0;
  int depth_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
};

// A list cell or a control construct that chains goals to the right (A, B / A ; B / A -> B /
// A *-> B).  Their second argument continues the chain: the reader and the clause compiler walk
// such chains without recursing in C, so a body of 100,000 goals is as deep as one of two.
bool is_chain_cell(term_t t) {
  static const functor_t chains[] = {
      PL_new_functor(PL_new_atom(","), 2), PL_new_functor(PL_new_atom(";"), 2),
      PL_new_functor(PL_new_atom("->"), 2), PL_new_functor(PL_new_atom("*->"), 2)};
  if (PL_is_pair(t)) return true;
  for (const functor_t f : chains)
    if (PL_is_functor(t, f)) return true;
  return false;
}

// rmdp_too_deep(+Term, -Max): Term is nested more than Max levels deep.
foreign_t pl_too_deep(term_t a0, int, void*) {
  return too_deep(a0, kMaxNesting) && PL_unify_integer(a0 + 1, kMaxNesting);
}

}  // namespace

std::optional<TextPosition> bracket_excess(std::string_view text) {
  return BracketScanner(text).run();
}

std::string nesting_message(const char* what) {
  static_assert(kMaxNesting == 1000, "update the message");
  return std::string(what) +
         " is nested more than 1,000 levels deep (the limit for knowledge-base text)";
}

void check_query_nesting(std::string_view goal) {
  if (const auto at = bracket_excess(goal))
    throw QueryError(ErrorKind::syntax, one_diag(ErrorKind::syntax, nesting_message("query"),
                                                 SourceLocation{"<query>", at->line, at->column}));
}

// Uses an explicit stack with one term reference per level, never the C stack.
bool too_deep(term_t t, int max) {
  struct Level {
    term_t term;
    std::size_t next;  // next argument to visit, 1-based
    std::size_t arity;
  };
  std::vector<Level> stack;
  std::vector<term_t> refs;  // refs[d]: the term visited at level d
  // Push `src` if it is compound; false if that exceeds `max`.
  const auto enter = [&](term_t src) {
    atom_t name = 0;
    std::size_t arity = 0;
    if (!PL_get_compound_name_arity(src, &name, &arity)) return true;
    if (static_cast<int>(stack.size()) >= max) return false;
    if (refs.size() == stack.size()) refs.push_back(PL_new_term_ref());
    const term_t r = refs[stack.size()];
    if (!PL_put_term(r, src)) return false;
    stack.push_back(Level{r, 1, arity});
    return true;
  };
  if (!enter(t)) return true;
  while (!stack.empty()) {
    Level& top = stack.back();
    if (top.next > top.arity) {
      stack.pop_back();
      continue;
    }
    const std::size_t i = top.next++;
    if (i == 2 && top.arity == 2 && is_chain_cell(top.term)) {  // a chain's tail: same level
      if (!PL_get_arg(2, top.term, top.term)) return false;
      atom_t name = 0;
      std::size_t arity = 0;
      if (PL_get_compound_name_arity(top.term, &name, &arity)) {
        top.next = 1;
        top.arity = arity;
      } else {
        stack.pop_back();
      }
      continue;
    }
    const std::size_t level = stack.size();
    if (refs.size() == level) refs.push_back(PL_new_term_ref());
    if (!PL_get_arg(i, top.term, refs[level])) return false;
    if (!enter(refs[level])) return true;
  }
  return false;
}

void register_nesting_predicate() {
  check(PL_register_foreign_in_module("rmdp_kb_rt", "rmdp_too_deep", 2,
                                      reinterpret_cast<void*>(&pl_too_deep), PL_FA_VARARGS),
        "register rmdp_too_deep/2");
}

}  // namespace rmdp::kb::detail
