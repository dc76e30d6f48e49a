#pragma once
// Figures drawn by the gnuplot program at run time (no image library is linked), started without
// a shell so that no path is ever parsed as a command.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::experiment {

/// The gnuplot program cannot be started (not installed, not on PATH).
class MissingGnuplot : public Error {
 public:
  using Error::Error;
};

/// A gnuplot single-quoted string literal: no escapes inside except '' for a quote. Throws
/// std::invalid_argument for a newline, which would end the command.
std::string gnuplot_string(std::string_view text);

struct ProgramOutput {
  int status = 0;      ///< the exit status; 128 + N when killed by signal N
  std::string output;  ///< everything it wrote to its standard output
};

/// Runs argv[0], found on PATH, with argv (no shell), standard input /dev/null, standard output
/// captured and standard error the caller's. std::nullopt when the program cannot be started.
std::optional<ProgramOutput> run_program(const std::vector<std::string>& argv);

/// Whether `program --version` runs and exits 0.
bool gnuplot_available(const std::string& program);

/// Draws `script` with `program`: `program -e "format='FORMAT'; VARIABLES" SCRIPT`. The script
/// must draw to its standard output (no `set output`, or only `if (exists("output"))`): the
/// picture is captured from there and written to `target` atomically, so no half-drawn file is
/// ever seen and no temporary is left behind by a killed gnuplot. `format` is "svg" or "png";
/// `variables` are further gnuplot assignments (may be empty). Throws MissingGnuplot when the
/// program cannot be started, rmdp::Error naming the script when gnuplot fails or writes nothing.
void draw_gnuplot_figure(const std::string& program, const std::filesystem::path& script,
                         const std::string& format, const std::string& variables,
                         const std::filesystem::path& target);

}  // namespace rmdp::experiment
