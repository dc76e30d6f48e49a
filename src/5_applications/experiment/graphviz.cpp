#include "rmdp/5_applications/experiment/graphviz.hpp"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/program.hpp"

namespace rmdp::experiment {

namespace {

// Removes the file when it goes out of scope, after success or failure alike.
struct TemporaryFile {
  std::filesystem::path path;
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

std::filesystem::path temporary_beside(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  std::filesystem::path p = target;
  p += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + ".dot";
  return p;
}

}  // namespace

std::optional<std::string> dot_format_of(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".svg" || extension == ".png" || extension == ".pdf") return extension.substr(1);
  return std::nullopt;
}

void render_dot(const std::string& dot_text, const std::filesystem::path& target,
                const std::string& program) {
  const std::optional<std::string> format = dot_format_of(target);
  if (!format)
    throw std::invalid_argument("render_dot: \"" + target.string() +
                                "\" is not a .svg, .png or .pdf file");
  const TemporaryFile input{temporary_beside(target)};
  write_file_atomically(input.path, [&](std::ostream& out) { out << dot_text; });
  const std::optional<ProgramOutput> drawn =
      run_program({program, "-T" + *format, input.path.string()});
  const std::string cannot = "cannot render \"" + target.string() + "\": ";
  if (!drawn)
    throw MissingGraphviz(cannot + "the program '" + program +
                          "' was not found in PATH; rendering a graph needs graphviz (Debian: "
                          "apt-get install graphviz)");
  std::string messages = drawn->messages;
  while (!messages.empty() && (messages.back() == '\n' || messages.back() == ' '))
    messages.pop_back();
  const std::string said = messages.empty() ? "" : ":\n" + messages;
  if (drawn->status != 0)
    throw Error(cannot + program + " failed (exit status " + std::to_string(drawn->status) + ")" +
                said);
  if (drawn->output.empty()) throw Error(cannot + program + " drew nothing" + said);
  write_file_atomically(target, [&](std::ostream& out) { out << drawn->output; });
}

}  // namespace rmdp::experiment
