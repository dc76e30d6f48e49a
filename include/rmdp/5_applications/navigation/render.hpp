#pragma once
// Pictures of a navigation map, with its goal and optionally a policy's arrows or its cells
// coloured by abstract state: as text, and as a PNG, SVG or PDF drawn by gnuplot (a runtime
// program; no image code lives here).

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "rmdp/5_applications/navigation/abstract_cells.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"

namespace rmdp::navigation {

/// The map as text, one line per row, each ending in '\n'.
///
/// Plain view (numbers false): one character per square, the map's own (`#` walls, room and
/// corridor letters, `+` doors, marker digits), `G` on the goal cells, and with `arrows` the arrow
/// `^ > v <` of every cell that has one in place of its character.
/// Number view (numbers true): four characters per square, ` ###` for a wall and the cell number
/// right-aligned otherwise (docs/navigation.md's table); with goals or arrows a fifth character
/// follows each square: `G`, the arrow, or a space.
/// `arrows`, when given, has one entry per cell of `map`; goals are cell numbers of `map`.
/// Throws std::invalid_argument otherwise.
std::string render_ascii(const GridMap& map, std::span<const int> goals,
                         const CellArrows* arrows = nullptr, bool numbers = false);

/// The image formats gnuplot writes for us. A PDF is vector graphics, sized at 96 squares of
/// pixels_per_cell to the inch (a 21-column map at 32 pixels is 7 inches wide: a page's width).
enum class ImageFormat { png, svg, pdf };

/// The format named by a file's extension (`.png`, `.svg`, `.pdf`, in any case), if any.
std::optional<ImageFormat> image_format_of(const std::filesystem::path& path);

/// How write_gnuplot_image() draws.
struct PictureOptions {
  ImageFormat format = ImageFormat::png;
  int pixels_per_cell = 32;         ///< the image is num_cols x num_rows squares of this size
  bool numbers = true;              ///< draw the cell numbers (small, in each square's corner)
  std::string gnuplot = "gnuplot";  ///< the program, looked up in PATH
  /// When given (one σ per cell of the map), every free square takes its σ's colour and carries
  /// its σ number, and a legend right of the map names each σ that has a cell. The picture grows
  /// by the legend's width, and by its height where the map is lower than the legend.
  const CellSigmas* abstraction = nullptr;
};

/// The gnuplot script that draws `map`: rooms dark, corridors white, doors and markers labelled,
/// thick walls, the goal, cell numbers and arrows, written to `output` with the title `title`.
/// It picks the pngcairo terminal when this gnuplot has it, else png. Throws
/// std::invalid_argument when options.abstraction does not fit `map`.
std::string gnuplot_script(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                           const std::filesystem::path& output, const std::string& title,
                           const PictureOptions& options = {});

/// Runs gnuplot on gnuplot_script() and puts the picture at `path` whole or not at all: gnuplot
/// writes a temporary file beside `path` (`PATH.tmp-<pid>-<n>`) that is renamed over it once
/// gnuplot has exited successfully and left a non-empty file; on any failure every temporary is
/// removed and `path` is left as it was. Throws rmdp::Error naming `path` when gnuplot cannot be
/// started (not installed: the message says so) or fails (the message quotes its error output).
void write_gnuplot_image(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                         const std::filesystem::path& path, const std::string& title,
                         const PictureOptions& options = {});

/// write_gnuplot_image() as PNG / as SVG, with the default options.
void write_gnuplot_png(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                       const std::filesystem::path& path, const std::string& title);
void write_gnuplot_svg(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                       const std::filesystem::path& path, const std::string& title);

}  // namespace rmdp::navigation
