#pragma once
// Graphs drawn by graphviz's dot program at run time (no graph-drawing library is linked), started
// without a shell so that no path is ever parsed as a command.

#include <filesystem>
#include <optional>
#include <string>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::experiment {

/// The dot program cannot be started (graphviz not installed, or not on PATH).
class MissingGraphviz : public Error {
 public:
  using Error::Error;
};

/// The output format dot is asked for: the extension of `path` when it is one dot renders
/// (`svg`, `png`, `pdf`, in any case), nothing otherwise.
std::optional<std::string> dot_format_of(const std::filesystem::path& path);

/// Renders the graph `dot_text` (the dot language) with `program -T<FORMAT>` to `target`, the
/// format by its extension (dot_format_of). The picture appears whole or not at all: dot reads a
/// temporary file beside `target` (removed afterwards) and its output is written atomically.
/// Throws std::invalid_argument for an extension dot_format_of does not know; MissingGraphviz,
/// naming the program and the Debian package, when the program cannot be started; rmdp::Error
/// quoting dot's messages when it fails or writes nothing.
void render_dot(const std::string& dot_text, const std::filesystem::path& target,
                const std::string& program = "dot");

}  // namespace rmdp::experiment
