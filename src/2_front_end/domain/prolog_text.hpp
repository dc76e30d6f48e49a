#pragma once
// A cheap scan of the Prolog text of a domain (kb blocks and files, and the goals of pre, goal,
// reward, constraint, outcomes and where) before the engine reads it, for the two problems the
// engine reports badly or not at all: a `/*` comment that never ends (Prolog's reader reports no
// usable place), and brackets nested so deeply that reading them would exhaust the C stack.

#include <cstddef>
#include <optional>
#include <string>

#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// The deepest nesting of brackets `(`, `[` and `{` allowed in Prolog text of a domain.
inline constexpr std::size_t max_prolog_nesting = 1'000;

struct PrologTextProblem {
  SourceLocation location;  ///< the offending `/*`, quote or bracket in the domain's files
  std::string message;
};

/// Scans `text` (its first byte at text.start) for an unterminated `/*` comment or quoted item,
/// and for brackets nested deeper than `max_nesting`; quotes, `0'c` character codes and comments
/// are skipped as Prolog reads them. Returns the first problem, if any.
std::optional<PrologTextProblem> scan_prolog_text(const SourceText& text,
                                                  std::size_t max_nesting = max_prolog_nesting);

}  // namespace rmdp::domain
