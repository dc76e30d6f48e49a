// Value conversion: Prolog terms <-> rmdp::kb::Value, and query results as Solutions.
#pragma once

#include <SWI-Prolog.h>

#include "rmdp/2_front_end/kb/value.hpp"

namespace rmdp::kb::detail {

// Guards the C++ stack against s(s(s(...))) and cyclic terms: 2,000 levels fit in every stack the
// engine runs on, also with the larger frames of a sanitizer build (10,000 overflowed 8 MB there).
constexpr int kMaxValueDepth = 2000;

// A deep copy of `t`; QueryError if it is nested more than kMaxValueDepth levels below `depth`
// or holds an integer wider than 64 bits.
Value value_of(term_t t, int depth);
// Put `v` into `t`; std::invalid_argument if it is nested too deeply.
void put_value(term_t t, const Value& v, int depth = 0);
// `names`: the list of reported variable names; `rows`: one list of values per solution.
Solutions rows_of(term_t names, term_t rows);

}  // namespace rmdp::kb::detail
