// rmdp::kb errors and their messages.  See error.hpp.
#include "rmdp/2_front_end/kb/error.hpp"

#include <utility>

namespace rmdp::kb {

std::string_view to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::syntax:
      return "syntax error";
    case ErrorKind::sandbox:
      return "sandbox violation";
    case ErrorKind::load:
      return "load error";
    case ErrorKind::runtime:
      return "runtime error";
    case ErrorKind::time_limit:
      return "time limit exceeded";
    case ErrorKind::stack_limit:
      return "stack limit exceeded";
    case ErrorKind::usage:
      return "usage error";
  }
  return "error";
}

std::string Diagnostic::to_string() const {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += ':' + std::to_string(where.line);
      if (where.column > 0) out += ':' + std::to_string(where.column);
    }
    out += ": ";
  }
  out += severity == Severity::warning ? "warning: " : "error: ";
  out += message;
  return out;
}

namespace {
std::string join(const std::vector<Diagnostic>& d) {
  std::string out;
  for (const auto& x : d) {
    if (!out.empty()) out += '\n';
    out += x.to_string();
  }
  return out.empty() ? std::string("rmdp::kb error") : out;
}
}  // namespace

Error::Error(ErrorKind kind, std::vector<Diagnostic> diagnostics)
    : rmdp::Error(join(diagnostics)), kind_(kind), diags_(std::move(diagnostics)) {}

const SourceLocation& Error::where() const noexcept {
  static const SourceLocation none{};
  return diags_.empty() ? none : diags_.front().where;
}

}  // namespace rmdp::kb
