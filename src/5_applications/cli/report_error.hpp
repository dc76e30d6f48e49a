#pragma once

#include <exception>
#include <iosfwd>

namespace rmdp::cli {

/// Prints the exception in flight (call inside a catch block) to `err`: library errors that carry
/// their location (`FILE:LINE:COL: error: ...`) verbatim, an abstraction error with the flag its
/// value came from (`rmdp: error: --abstract-types: ...`), anything else as `rmdp: error: WHAT`.
void report_current_exception(std::ostream& err);

}  // namespace rmdp::cli
