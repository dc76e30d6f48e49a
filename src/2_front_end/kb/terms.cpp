// Reading and building Prolog terms.  See terms.hpp.
#include "terms.hpp"

#include "diagnostics.hpp"
#include "prolog_guards.hpp"

namespace rmdp::kb::detail {

std::string text_of(term_t t) {
  StringsMark mark;
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s,
                     CVT_ATOM | CVT_STRING | CVT_INTEGER | CVT_FLOAT | REP_UTF8 | BUF_DISCARDABLE))
    return {};
  return std::string(s, len);
}

std::string writeq_of(term_t t) {
  StringsMark mark;
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s, CVT_WRITEQ | REP_UTF8 | BUF_DISCARDABLE))
    return "<unprintable term>";
  return std::string(s, len);
}

int int_of(term_t t) {
  int v = 0;
  return PL_get_integer(t, &v) ? v : 0;
}

term_t arg(term_t t, std::size_t i) {
  term_t a = PL_new_term_ref();
  check(PL_get_arg(i, t, a), "PL_get_arg");
  return a;
}

void put_text(term_t t, std::string_view s, int type) {
  check(PL_put_chars(t, type | REP_UTF8, s.size(), s.data()), "PL_put_chars");
}

bool is_flat_ground(term_t t) {
  atom_t name = 0;
  size_t arity = 0;
  if (!PL_get_name_arity(t, &name, &arity)) return false;
  term_t x = PL_new_term_ref();
  for (size_t i = 1; i <= arity; ++i) {
    if (!PL_get_arg(i, t, x)) return false;
    if (!PL_is_atom(x) && !PL_is_integer(x)) return false;
  }
  return true;
}

}  // namespace rmdp::kb::detail
