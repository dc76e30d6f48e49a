// Reading and building Prolog terms: text, arguments, lists.
#pragma once

#include <SWI-Prolog.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace rmdp::kb::detail {

// Text of an atom, string or number (UTF-8); empty for anything else.
std::string text_of(term_t t);
// writeq/1 rendering of any term.
std::string writeq_of(term_t t);
// The integer `t`, or 0 if it is not one that fits an int.
int int_of(term_t t);
// A new reference to argument `i` (1-based) of compound `t`.
term_t arg(term_t t, std::size_t i);
// Put UTF-8 text `s` into `t` as a string (or, with type PL_ATOM, an atom).
void put_text(term_t t, std::string_view s, int type = PL_STRING);
// An atom, or a compound whose arguments are all atoms or integers.
bool is_flat_ground(term_t t);

// Iterate over a proper list.
template <class F>
void for_each_element(term_t list, F&& f) {
  term_t tail = PL_copy_term_ref(list);
  term_t head = PL_new_term_ref();
  while (PL_get_list(tail, head, tail)) f(head);
}

}  // namespace rmdp::kb::detail
