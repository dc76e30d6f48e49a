#pragma once
// Figures drawn by the gnuplot program at run time (no image library is linked), started without
// a shell so that no path is ever parsed as a command.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/base/program.hpp"

namespace rmdp::experiment {

/// The gnuplot program cannot be started (not installed, not on PATH).
class MissingGnuplot : public Error {
 public:
  using Error::Error;
};

/// A gnuplot single-quoted string literal: no escapes inside except '' for a quote. Throws
/// std::invalid_argument for a newline, which would end the command.
std::string gnuplot_string(std::string_view text);

/// Whether `program --version` runs and exits 0.
bool gnuplot_available(const std::string& program);

/// Draws `script` with `program`: `program -e "format='FORMAT'; VARIABLES" SCRIPT`. The script
/// must draw to its standard output (no `set output`, or only `if (exists("output"))`): the
/// picture is captured from there and written to `target` atomically, so no half-drawn file is
/// ever seen and no temporary is left behind by a killed gnuplot. `format` is "svg", "png" or
/// "pdf" (a PDF's creation date is set to the epoch: the same script gives the same file);
/// `variables` are further gnuplot assignments (may be empty). Throws MissingGnuplot when the
/// program cannot be started, rmdp::Error naming the script and quoting gnuplot's messages when
/// it fails or writes nothing. The messages of a figure that is drawn (gnuplot's warnings, such
/// as an empty y range of a flat curve) are dropped: they do not concern the reader.
void draw_gnuplot_figure(const std::string& program, const std::filesystem::path& script,
                         const std::string& format, const std::string& variables,
                         const std::filesystem::path& target);

}  // namespace rmdp::experiment
