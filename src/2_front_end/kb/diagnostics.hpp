// Diagnostics from the Prolog runtime: its diag/6 and error/5 terms as
// Diagnostics and exceptions, and internal errors of the engine.
#pragma once

#include <SWI-Prolog.h>

#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/error.hpp"

namespace rmdp::kb::detail {

// One error diagnostic, as a vector (built without an initializer_list:
// GCC 12 warns -Wmaybe-uninitialized on those).
std::vector<Diagnostic> one_diag(ErrorKind kind, std::string message, SourceLocation where = {});

// An Error "internal error in rmdp::kb engine: <what>".
[[noreturn]] void throw_internal(const std::string& what);
// throw_internal(what) if a Prolog C API call returned 0.
void check(int rc, const char* what);

// The ErrorKind the runtime names by an atom such as syntax or time_limit.
ErrorKind kind_from_text(const std::string& k);
// diag(Severity, Kind, File, Line, Col, Msg) -> Diagnostic
Diagnostic diag_of(term_t d);
// error(Kind, Msg, File, Line, Col) -> QueryError, or LimitExceeded for a limit
[[noreturn]] void throw_query_error(term_t e);

}  // namespace rmdp::kb::detail
