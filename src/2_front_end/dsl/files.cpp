// parse_text / parse_file: reading files and resolving `include`, `facts include`, `kb include`.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "detail/source.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::dsl {

namespace fs = std::filesystem;

namespace {

/// Why a file could not be read.
enum class ReadProblem { none, cannot_open, not_regular, too_large };

struct ReadResult {
  std::string text;
  ReadProblem problem = ReadProblem::none;
  std::uint64_t size = 0;  ///< of a file that is too large: its size (or more than the budget)
};

/// The whole content of a regular file of at most `budget` bytes. The file is opened without
/// blocking (a FIFO with no writer would block open) and checked to be regular before anything
/// is read: devices such as /dev/zero or /dev/urandom never end. At most budget + 1 bytes are
/// read, so a file that grows while it is read cannot exceed the budget either.
ReadResult read_file(const fs::path& path, std::uint64_t budget) {
  ReadResult result;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    result.problem = ReadProblem::cannot_open;
    return result;
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    result.problem = ReadProblem::cannot_open;
    return result;
  }
  if (!S_ISREG(info.st_mode)) {
    result.problem = ReadProblem::not_regular;
    return result;
  }
  if (static_cast<std::uint64_t>(info.st_size) > budget) {
    result.problem = ReadProblem::too_large;
    result.size = static_cast<std::uint64_t>(info.st_size);
    return result;
  }
  result.text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      result.problem = ReadProblem::cannot_open;
      return result;
    }
    if (n == 0) break;
    if (result.text.size() + static_cast<std::size_t>(n) > budget) {
      result.problem = ReadProblem::too_large;
      result.size = result.text.size() + static_cast<std::size_t>(n);
      return result;
    }
    result.text.append(buffer, static_cast<std::size_t>(n));
  }
  return result;
}

/// A path as it may be shown in a message: control characters (a NUL would end the message
/// where it is printed as a C string) are written as escapes.
std::string printable(const std::string& path) {
  std::string out;
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (byte < 0x20 || byte == 0x7F) {
      static const char digits[] = "0123456789abcdef";
      out += byte == 0 ? std::string("\\0")
                       : std::string("\\x") + digits[byte >> 4] + digits[byte & 15];
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string mebibytes(std::uint64_t bytes) {
  if (bytes % (std::uint64_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

/// Absolute, normalised form of a path (symbolic links resolved where the path exists).
fs::path resolve(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path canonical = fs::weakly_canonical(absolute, error);
  return error ? absolute.lexically_normal() : canonical;
}

/// Recursive expansion of one file's items; `stack_` holds the files being expanded (cycles,
/// depth), `includes_` and `bytes_` what was read so far (ParseLimits).
class Resolver {
 public:
  Resolver(const ParseLimits& limits, std::uint64_t top_file_bytes)
      : limits_(limits), bytes_(top_file_bytes) {}

  void expand(const detail::Source& source, const fs::path& resolved, std::vector<ast::Item>& out) {
    stack_.push_back({resolved, source.name()});
    ast::File file = detail::parse_source(source);
    for (auto& item : file.items) {
      if (const auto* include = std::get_if<ast::Include>(&item)) {
        const Target target = locate(source, include->path, include->path_location);
        check_cycle(source, *include, target);
        if (stack_.size() > limits_.max_include_depth) {
          detail::fail_at(source, include->path_location,
                          "includes nested more than " + std::to_string(limits_.max_include_depth) +
                              " deep (from " + stack_.front().name + ")");
        }
        std::string text = load(source, include->path, include->path_location, target);
        expand(detail::Source(target.name, std::move(text)), target.resolved, out);
        continue;
      }
      if (auto* facts = std::get_if<ast::Facts>(&item); facts && facts->include) {
        fill(source, *facts->include);
        facts->atoms = detail::parse_facts_source(
            detail::Source(facts->include->content.start.file, facts->include->content.text));
      } else if (auto* kb = std::get_if<ast::KnowledgeBase>(&item); kb && kb->include) {
        fill(source, *kb->include);
        kb->code = kb->include->content;
      }
      out.push_back(std::move(item));
    }
    stack_.pop_back();
  }

 private:
  struct Target {
    std::string name;   // the name used in locations: the including file's folder / path
    fs::path resolved;  // absolute, normalised
  };
  struct Open {
    fs::path resolved;
    std::string name;
  };

  static Target locate(const detail::Source& including, const std::string& path,
                       const ast::SourceLocation& at) {
    // A NUL cannot be part of a file name; the path would silently end there.
    if (path.find('\0') != std::string::npos) {
      detail::fail_at(including, at,
                      "the included path \"" + printable(path) + "\" contains a NUL byte");
    }
    const fs::path name = (fs::path(including.name()).parent_path() / path).lexically_normal();
    return {name.string(), resolve(fs::path(including.name()).parent_path() / path)};
  }

  std::string load(const detail::Source& including, const std::string& path,
                   const ast::SourceLocation& at, const Target& target) {
    if (++includes_ > limits_.max_includes) {
      detail::fail_at(including, at,
                      "more than " + std::to_string(limits_.max_includes) +
                          " included files (each include counts, also of a file already "
                          "included)");
    }
    const std::uint64_t budget =
        limits_.max_total_bytes > bytes_ ? limits_.max_total_bytes - bytes_ : 0;
    ReadResult read = read_file(target.resolved, budget);
    const std::string shown =
        "\"" + printable(path) + "\" (resolved to " + printable(target.resolved.string()) + ")";
    switch (read.problem) {
      case ReadProblem::none:
        break;
      case ReadProblem::cannot_open:
        detail::fail_at(including, at, "cannot open included file " + shown);
      case ReadProblem::not_regular:
        detail::fail_at(including, at, "included file " + shown + " is not a regular file");
      case ReadProblem::too_large:
        detail::fail_at(including, at,
                        "included file " + shown + " would make the files read exceed " +
                            mebibytes(limits_.max_total_bytes) + " in total");
    }
    bytes_ += read.text.size();
    return std::move(read.text);
  }

  void check_cycle(const detail::Source& including, const ast::Include& include,
                   const Target& target) const {
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i].resolved != target.resolved) continue;
      std::string chain;
      for (std::size_t j = i; j < stack_.size(); ++j) chain += stack_[j].name + " -> ";
      detail::fail_at(including, include.path_location, "include cycle: " + chain + target.name);
    }
  }

  void fill(const detail::Source& including, ast::IncludeRef& ref) {
    const Target target = locate(including, ref.path, ref.location);
    ref.resolved_path = target.resolved.string();
    ref.content = {load(including, ref.path, ref.location, target), {target.name, 1, 1}};
  }

  const ParseLimits& limits_;
  std::uint64_t bytes_;
  std::size_t includes_ = 0;
  std::vector<Open> stack_;
};

}  // namespace

ast::File parse_text(std::string_view text, const std::string& file_name) {
  return detail::parse_source(detail::Source(file_name, std::string(text)));
}

ast::File parse_file(const fs::path& path, const ParseLimits& limits) {
  const fs::path resolved = resolve(path);
  ReadResult read = read_file(resolved, limits.max_total_bytes);
  const std::string shown =
      "\"" + printable(path.string()) + "\" (resolved to " + printable(resolved.string()) + ")";
  switch (read.problem) {
    case ReadProblem::none:
      break;
    case ReadProblem::cannot_open:
      throw Error("cannot open file " + shown);
    case ReadProblem::not_regular:
      throw Error("file " + shown + " is not a regular file");
    case ReadProblem::too_large:
      throw Error("file " + shown + " is larger than " + mebibytes(limits.max_total_bytes));
  }
  ast::File file{path.string(), {}};
  Resolver resolver(limits, read.text.size());
  resolver.expand(detail::Source(path.string(), std::move(read.text)), resolved, file.items);
  return file;
}

}  // namespace rmdp::dsl
