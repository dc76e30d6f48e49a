// The nesting limit of knowledge-base text and of the terms Prolog reads from it.
//
// The engine runs libswipl with --no-signals, which also turns off its
// C-stack guard (a SIGSEGV handler on an alternate signal stack): reading
// text nested about 15,000 brackets deep, or compiling a clause with a
// 75,000-deep operator chain such as 1+1+...+1, overflows the C stack of
// the calling thread and kills the process.  Both recursions are bounded
// by refusing deeper terms first: the brackets of the text are counted
// before Prolog reads it (bracket_excess), and the depth of every term
// read is measured without recursion (too_deep, behind the runtime's
// rmdp_too_deep/2) before anything else touches it.  1,000 levels need
// well under 1 MB of C stack.
#pragma once

#include <SWI-Prolog.h>

#include <optional>
#include <string>
#include <string_view>

namespace rmdp::kb::detail {

constexpr int kMaxNesting = 1000;

struct TextPosition {
  int line = 0;    // 1-based, in the text
  int column = 0;  // 1-based
};

// Position of the first bracket in `text` that opens level kMaxNesting + 1,
// skipping comments, quoted items and 0'c character codes.  The count is
// reset at each clause end (". "), so one unbalanced clause cannot make
// the rest of the text look deep.
std::optional<TextPosition> bracket_excess(std::string_view text);

// "<what> is nested more than 1,000 levels deep (...)"
std::string nesting_message(const char* what);

// QueryError (syntax, at <query>:LINE:COL) if `goal` nests brackets too deeply.
void check_query_nesting(std::string_view goal);

// True if term `t` is nested more than `max` levels deep.  List tails and
// the right-hand sides of goal chains do not count (a list of a million
// elements is one level), every other argument does.  Precondition: `t` is
// acyclic (read terms are).
bool too_deep(term_t t, int max);

// Register rmdp_kb_rt:rmdp_too_deep(+Term, -Max).
void register_nesting_predicate();

}  // namespace rmdp::kb::detail
