// Diagnostics from the Prolog runtime.  See diagnostics.hpp.
#include "diagnostics.hpp"

#include <utility>

#include "terms.hpp"

namespace rmdp::kb::detail {

std::vector<Diagnostic> one_diag(ErrorKind kind, std::string message, SourceLocation where) {
  std::vector<Diagnostic> v(1);
  v[0].kind = kind;
  v[0].message = std::move(message);
  v[0].where = std::move(where);
  return v;
}

void throw_internal(const std::string& what) {
  throw Error(ErrorKind::runtime,
              one_diag(ErrorKind::runtime, "internal error in rmdp::kb engine: " + what));
}

void check(int rc, const char* what) {
  if (rc == 0) throw_internal(what);
}

ErrorKind kind_from_text(const std::string& k) {
  if (k == "syntax") return ErrorKind::syntax;
  if (k == "sandbox") return ErrorKind::sandbox;
  if (k == "load") return ErrorKind::load;
  if (k == "time_limit") return ErrorKind::time_limit;
  if (k == "stack_limit") return ErrorKind::stack_limit;
  if (k == "usage") return ErrorKind::usage;
  return ErrorKind::runtime;  // runtime, singleton, ...
}

Diagnostic diag_of(term_t d) {
  Diagnostic out;
  out.severity =
      text_of(arg(d, 1)) == "warning" ? Diagnostic::Severity::warning : Diagnostic::Severity::error;
  out.kind = kind_from_text(text_of(arg(d, 2)));
  out.where.file = text_of(arg(d, 3));
  out.where.line = int_of(arg(d, 4));
  out.where.column = int_of(arg(d, 5));
  out.message = text_of(arg(d, 6));
  return out;
}

void throw_query_error(term_t e) {
  const ErrorKind k = kind_from_text(text_of(arg(e, 1)));
  SourceLocation where;
  where.file = text_of(arg(e, 3));
  where.line = int_of(arg(e, 4));
  where.column = int_of(arg(e, 5));
  auto diags = one_diag(k, text_of(arg(e, 2)), std::move(where));
  if (k == ErrorKind::time_limit || k == ErrorKind::stack_limit)
    throw LimitExceeded(k, std::move(diags));
  throw QueryError(k, std::move(diags));
}

}  // namespace rmdp::kb::detail
