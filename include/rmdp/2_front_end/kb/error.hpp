// rmdp::kb errors: what the engine reports about Prolog text and goals.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::kb {

enum class ErrorKind {
  syntax,       // the text could not be read
  sandbox,      // a clause, directive or query calls something not allowed
  load,         // a clause could not be added (e.g. redefines a builtin)
  runtime,      // a Prolog exception while running a goal
  time_limit,   // the goal ran longer than the time limit
  stack_limit,  // the goal needed more than the stack limit
  usage,        // API misuse (unknown module, bad predicate indicator, ...)
};

[[nodiscard]] std::string_view to_string(ErrorKind kind) noexcept;

struct SourceLocation {
  std::string file;  // source name given to consult(); empty if unknown
  int line = 0;      // 1-based line in `file` (already offset); 0 = unknown
  int column = 0;    // 1-based column; 0 = unknown
};

struct Diagnostic {
  enum class Severity { error, warning };
  Severity severity = Severity::error;
  ErrorKind kind = ErrorKind::runtime;
  SourceLocation where;
  std::string message;

  // "FILE:LINE:COL: error: message" (parts that are unknown are omitted).
  [[nodiscard]] std::string to_string() const;
};

// Base class of everything the engine throws for Prolog-side problems.
// what() is the list of diagnostics, one per line, as Diagnostic::to_string.
class Error : public rmdp::Error {
 public:
  Error(ErrorKind kind, std::vector<Diagnostic> diagnostics);
  [[nodiscard]] ErrorKind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const noexcept { return diags_; }
  // Location of the first diagnostic (may be empty).
  [[nodiscard]] const SourceLocation& where() const noexcept;

 private:
  ErrorKind kind_;
  std::vector<Diagnostic> diags_;
};

// consult() failed; nothing of that consult call was kept.
class ConsultError : public Error {
 public:
  using Error::Error;
};

// A query could not be parsed/checked or raised an exception.
class QueryError : public Error {
 public:
  using Error::Error;
};

// A query exceeded its time or stack limit (kind() tells which).  The
// engine has recovered and can be used for the next query.
class LimitExceeded : public QueryError {
 public:
  using QueryError::QueryError;
};

}  // namespace rmdp::kb
