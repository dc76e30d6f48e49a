#include "rmdp/5_applications/experiment/gnuplot.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "rmdp/0_base/base/atomic_file.hpp"

namespace rmdp::experiment {

std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\n' || c == '\r') throw std::invalid_argument("a newline in a gnuplot string");
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

namespace {

// Cairo stamps a PDF with the time it was drawn; the same data must give the same file (a study
// run on SLURM and in one process report alike), so the stamp becomes the epoch. Same length:
// the PDF's cross-reference offsets stay right.
void fix_creation_date(std::string& pdf) {
  static constexpr std::string_view key = "/CreationDate (D:";
  static constexpr std::string_view epoch = "19700101000000";
  const std::size_t at = pdf.find(key);
  if (at == std::string::npos || at + key.size() + epoch.size() > pdf.size()) return;
  pdf.replace(at + key.size(), epoch.size(), epoch);
}

}  // namespace

bool gnuplot_available(const std::string& program) {
  const std::optional<ProgramOutput> version = run_program({program, "--version"});
  return version && version->status == 0;
}

void draw_gnuplot_figure(const std::string& program, const std::filesystem::path& script,
                         const std::string& format, const std::string& variables,
                         const std::filesystem::path& target) {
  const std::string assignments =
      "format=" + gnuplot_string(format) + (variables.empty() ? "" : "; " + variables);
  const std::optional<ProgramOutput> drawn =
      run_program({program, "-e", assignments, script.string()});
  if (!drawn) throw MissingGnuplot("gnuplot (\"" + program + "\") cannot be run");
  std::string messages = drawn->messages;
  while (!messages.empty() && (messages.back() == '\n' || messages.back() == ' '))
    messages.pop_back();
  const std::string said = messages.empty() ? "" : ":\n" + messages;
  if (drawn->status != 0)
    throw Error("gnuplot failed on \"" + script.string() + "\" (exit status " +
                std::to_string(drawn->status) + ")" + said);
  if (drawn->output.empty())
    throw Error("gnuplot drew nothing from \"" + script.string() + "\"" + said);
  std::string picture = drawn->output;
  if (format == "pdf") fix_creation_date(picture);
  write_file_atomically(target, [&](std::ostream& out) { out << picture; });
}

}  // namespace rmdp::experiment
