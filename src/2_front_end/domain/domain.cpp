// The checked domain: its error type, its queries, and check() (the checker is checker.hpp).

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "checker.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::domain {
namespace {

std::string where(const SourceLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

// "FILE:LINE:COL: error: MESSAGE", plus the source line and a caret when the file is a regular
// file that can be read (opened without blocking: the name may be anything, e.g. of a FIFO).
std::string render(const SourceLocation& location, const std::string& message) {
  std::string out = where(location) + ": error: " + message;
  const int fd = ::open(location.file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return out;
  struct stat info {};
  const bool regular = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
  ::close(fd);
  if (!regular) return out;
  std::ifstream in(location.file);
  std::string line;
  for (std::size_t n = 0; in && n < location.line && std::getline(in, line); ++n) {
  }
  if (in && location.line > 0 && location.column > 0) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string caret;
    for (std::size_t i = 0; i + 1 < location.column && i < line.size(); ++i)
      caret += line[i] == '\t' ? '\t' : ' ';
    for (char& c : line)
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F)
        c = '?';  // a NUL would end the message
    out += "\n  " + line + "\n  " + caret + "^";
  }
  return out;
}

}  // namespace

DomainError::DomainError(SourceLocation location, std::string message)
    : Error(render(location, message)),
      location_(std::move(location)),
      message_(std::move(message)) {}

std::vector<PredicateId> Domain::fluents() const {
  std::vector<PredicateId> out;
  for (PredicateId p = 0; p < vocabulary->num_predicates(); ++p)
    if (vocabulary->predicate(p).kind == model::PredicateKind::state &&
        role[p] == StateRole::fluent)
      out.push_back(p);
  return out;
}

std::vector<PredicateId> Domain::derived() const {
  std::vector<PredicateId> out;
  for (PredicateId p = 0; p < vocabulary->num_predicates(); ++p)
    if (vocabulary->predicate(p).kind == model::PredicateKind::state &&
        role[p] == StateRole::derived)
      out.push_back(p);
  return out;
}

Domain check(const dsl::ast::File& file, const TaskAssignment& task) {
  return Checker(file, task).run();
}

Domain load_domain(const std::string& path, const TaskAssignment& task) {
  return load_domain(path, PpddlInputs{}, task);
}

}  // namespace rmdp::domain
