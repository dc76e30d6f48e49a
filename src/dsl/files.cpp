// parse_text / parse_file: reading files and resolving `include`, `facts include`, `kb include`.

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "detail/source.hpp"
#include "rmdp/dsl/parser.hpp"

namespace rmdp::dsl {

namespace fs = std::filesystem;

namespace {

/// The whole content of a regular file, or nothing if it cannot be read.
std::optional<std::string> read_file(const fs::path& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(content).str();
}

/// Absolute, normalised form of a path (symbolic links resolved where the path exists).
fs::path resolve(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path canonical = fs::weakly_canonical(absolute, error);
  return error ? absolute.lexically_normal() : canonical;
}

/// Recursive expansion of one file's items; `stack_` holds the files being expanded (cycles).
class Resolver {
 public:
  void expand(const detail::Source& source, const fs::path& resolved, std::vector<ast::Item>& out) {
    stack_.push_back({resolved, source.name()});
    ast::File file = detail::parse_source(source);
    for (auto& item : file.items) {
      if (const auto* include = std::get_if<ast::Include>(&item)) {
        const Target target = locate(source, include->path);
        check_cycle(source, *include, target);
        const std::string text = load(source, include->path, include->path_location, target);
        expand(detail::Source(target.name, text), target.resolved, out);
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

  static Target locate(const detail::Source& including, const std::string& path) {
    const fs::path name = (fs::path(including.name()).parent_path() / path).lexically_normal();
    return {name.string(), resolve(fs::path(including.name()).parent_path() / path)};
  }

  static std::string load(const detail::Source& including, const std::string& path,
                          const ast::SourceLocation& at, const Target& target) {
    std::optional<std::string> text = read_file(target.resolved);
    if (!text) {
      detail::fail_at(including, at,
                      "cannot open included file \"" + path + "\" (resolved to " +
                          target.resolved.string() + ")");
    }
    return std::move(*text);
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

  static void fill(const detail::Source& including, ast::IncludeRef& ref) {
    const Target target = locate(including, ref.path);
    ref.resolved_path = target.resolved.string();
    ref.content = {load(including, ref.path, ref.location, target), {target.name, 1, 1}};
  }

  std::vector<Open> stack_;
};

}  // namespace

ast::File parse_text(std::string_view text, const std::string& file_name) {
  return detail::parse_source(detail::Source(file_name, std::string(text)));
}

ast::File parse_file(const fs::path& path) {
  const fs::path resolved = resolve(path);
  std::optional<std::string> text = read_file(resolved);
  if (!text) {
    throw Error("cannot open file \"" + path.string() + "\" (resolved to " + resolved.string() +
                ")");
  }
  ast::File file{path.string(), {}};
  Resolver resolver;
  resolver.expand(detail::Source(path.string(), std::move(*text)), resolved, file.items);
  return file;
}

}  // namespace rmdp::dsl
