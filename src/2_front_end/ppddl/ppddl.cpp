// load / lower_text: reading the PPDDL files, choosing the domain and the problem, lowering.

#include "rmdp/2_front_end/ppddl/ppddl.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "detail/lowering.hpp"
#include "detail/model.hpp"
#include "detail/numbers.hpp"
#include "detail/sexp.hpp"
#include "detail/source.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace rmdp::ppddl {

namespace fs = std::filesystem;

namespace {

/// The text of a regular file of at most `budget` bytes, opened without blocking (a FIFO) and
/// checked to be regular before anything is read (a device never ends).
std::string read_file(const fs::path& path, std::size_t budget) {
  const std::string shown = "\"" + path.string() + "\"";
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw Error("cannot open file " + shown);
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw Error("cannot open file " + shown);
  if (!S_ISREG(info.st_mode)) throw Error("file " + shown + " is not a regular file");
  const std::string too_large = "the PPDDL files together are larger than " +
                                std::to_string(max_input_bytes >> 20) + " MiB (at " + shown + ")";
  if (static_cast<std::uint64_t>(info.st_size) > budget) throw Error(too_large);
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error("cannot read file " + shown);
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > budget) throw Error(too_large);
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

void check(const LoweringSettings& settings) {
  if (settings.discount && !(*settings.discount >= 0.0 && *settings.discount < 1.0))
    throw Error("LoweringSettings::discount must be in [0, 1), got " +
                detail::exact_spelling(*settings.discount));
  if (settings.horizon && *settings.horizon < 1)
    throw Error("LoweringSettings::horizon must be at least 1");
  if (settings.horizon && *settings.horizon > static_cast<std::size_t>(INT64_MAX))
    throw Error("LoweringSettings::horizon is too large");
}

std::string names_of(const std::vector<detail::ProblemDef>& problems) {
  std::string out;
  for (const auto& p : problems) out += (out.empty() ? "" : ", ") + p.name.spelling;
  return out;
}

const detail::ProblemDef& choose_problem(const detail::Definitions& defs, const std::string& file,
                                         const std::string& wanted) {
  if (defs.problems.empty()) throw Error(file + " holds no (define (problem NAME) ...)");
  if (!wanted.empty()) {
    for (const auto& p : defs.problems)
      if (p.name.key == detail::lower(wanted)) return p;
    throw SettingsError("LoweringSettings::problem",
                        "'" + wanted + "' is no problem of " + file +
                            " (its problems: " + names_of(defs.problems) + ")");
  }
  if (defs.problems.size() > 1)
    throw SettingsError(
        "LoweringSettings::problem",
        "must name one of the problems " + file + " holds (" + names_of(defs.problems) + ")");
  return defs.problems.front();
}

}  // namespace

dsl::ast::File lower_text(std::string_view domain_text, const std::string& domain_name,
                          std::string_view problem_text, const std::string& problem_name,
                          const LoweringSettings& settings) {
  check(settings);
  if (domain_text.size() + problem_text.size() > max_input_bytes)
    throw Error("the PPDDL texts together are larger than " +
                std::to_string(max_input_bytes >> 20) + " MiB");
  detail::Sources sources;
  detail::Definitions defs;
  const detail::Source domain_source(domain_name, std::string(domain_text));
  sources.add(&domain_source);
  detail::read(detail::parse_source(domain_source), sources, defs);
  std::optional<detail::Source> problem_source;
  std::string problem_file = domain_name;
  if (!problem_text.empty()) {
    // With a problem file, its problems are the ones to choose from (a domain file may hold
    // problems of its own); a domain it holds is one more to match the problem against.
    problem_source.emplace(problem_name, std::string(problem_text));
    sources.add(&*problem_source);
    problem_file = problem_name;
    detail::Definitions more;
    detail::read(detail::parse_source(*problem_source), sources, more);
    defs.problems = std::move(more.problems);
    for (auto& d : more.domains) defs.domains.push_back(std::move(d));
  }
  const detail::ProblemDef& problem = choose_problem(defs, problem_file, settings.problem);
  if (defs.domains.empty()) throw Error(domain_name + " holds no (define (domain NAME) ...)");
  const detail::DomainDef* domain = &defs.domains.front();
  if (defs.domains.size() > 1) {
    domain = nullptr;
    for (const auto& d : defs.domains)
      if (d.name.key == problem.domain.key) domain = &d;
  }
  if (problem.domain.key.empty())
    sources.fail(problem.location, "the problem has no (:domain NAME)");
  if (!domain || domain->name.key != problem.domain.key)
    sources.fail(problem.domain.location,
                 "the problem is of domain '" + problem.domain.spelling + "', but " +
                     (domain ? "the domain is '" + domain->name.spelling + "'"
                             : "no domain of that name is given"));
  return detail::lower(*domain, problem, sources, domain_name, settings);
}

dsl::ast::File load(const fs::path& domain, const fs::path& problem,
                    const LoweringSettings& settings) {
  const std::string domain_text = read_file(domain, max_input_bytes);
  std::string problem_text;
  if (!problem.empty()) problem_text = read_file(problem, max_input_bytes - domain_text.size());
  if (!problem.empty() && problem_text.empty())
    throw Error("file \"" + problem.string() + "\" is empty: it holds no problem");
  return lower_text(domain_text, domain.string(), problem_text, problem.string(), settings);
}

}  // namespace rmdp::ppddl
