#include "rmdp/5_applications/navigation/render.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "rmdp/0_base/base/program.hpp"

namespace rmdp::navigation {
namespace {

char arrow_char(Direction d) {
  switch (d) {
    case Direction::north:
      return '^';
    case Direction::east:
      return '>';
    case Direction::south:
      return 'v';
    case Direction::west:
      return '<';
    case Direction::goal:
      return 'G';
    case Direction::none:
      return ' ';
  }
  return ' ';
}

std::set<int> checked_goals(const GridMap& map, std::span<const int> goals,
                            const CellArrows* arrows) {
  std::set<int> out;
  for (const int g : goals) {
    if (g < 1 || static_cast<std::size_t>(g) > map.num_cells())
      throw std::invalid_argument("goal " + std::to_string(g) + " is not a cell of the map");
    out.insert(g);
  }
  if (arrows && arrows->direction.size() != map.num_cells())
    throw std::invalid_argument("the arrows have " + std::to_string(arrows->direction.size()) +
                                " cells, the map " + std::to_string(map.num_cells()));
  return out;
}

/// A gnuplot single-quoted string: no escapes inside except '' for a quote. A newline would end
/// the command, so none may get in.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\n' || c == '\r') throw std::invalid_argument("a newline in a gnuplot string");
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

std::string temporary_beside(const std::filesystem::path& target, const std::string& suffix) {
  static std::atomic<unsigned long> counter{0};
  std::filesystem::path p = target;
  p += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + suffix;
  return p.string();
}

/// Removes the files it names when it goes out of scope (after a failure, or the script and the
/// script after success).
struct TemporaryFiles {
  std::vector<std::string> paths;
  ~TemporaryFiles() {
    for (const std::string& p : paths) {
      std::error_code ignored;
      std::filesystem::remove(p, ignored);
    }
  }
};

}  // namespace

std::string render_ascii(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                         bool numbers) {
  const std::set<int> goal = checked_goals(map, goals, arrows);
  const bool suffix = numbers && (arrows != nullptr || !goal.empty());
  std::string out;
  for (std::size_t r = 0; r < map.num_rows(); ++r) {
    for (std::size_t c = 0; c < map.num_cols(); ++c) {
      const auto n = map.number_at(static_cast<int>(r), static_cast<int>(c));
      char mark = ' ';  // the character that shows goal or arrow, if any
      if (n) {
        if (arrows && arrows->at(*n) != Direction::none) mark = arrow_char(arrows->at(*n));
        if (goal.count(*n)) mark = 'G';
      }
      if (!numbers) {
        out += !n ? '#' : mark != ' ' ? mark : map.cell(*n).symbol;
        continue;
      }
      char field[8];
      if (n)
        std::snprintf(field, sizeof field, "%4d", *n);
      else
        std::snprintf(field, sizeof field, " ###");
      out += field;
      if (suffix) out += n ? mark : '#';
    }
    out += '\n';
  }
  return out;
}

namespace {

// A gnuplot data block of labels or arrows and the plot style that draws it.
struct Layer {
  std::string name, style;
  std::ostringstream rows;
  bool empty = true;
};

// Terminal, size and font for the image format.
void write_terminal(std::ostringstream& g, int width, int height, int font,
                    const PictureOptions& options) {
  if (options.format == ImageFormat::png) {
    g << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
      << "  set terminal pngcairo size " << width << "," << height << " font 'sans," << font + 2
      << "'\n"
      << "} else {\n"
      << "  set terminal png size " << width << "," << height << "\n"
      << "}\n";
  } else {
    g << "set terminal svg size " << width << "," << height << " font 'sans," << font + 2 << "'\n";
  }
}

// Output file, title, and axes that put cell (row, column) at x = column, y = row.
void write_axes(std::ostringstream& g, const std::filesystem::path& output,
                const std::string& title, int cols, int rows, int height, int title_px) {
  // Plain text: room and cell names must not be read as enhanced-text markup.
  g << "set termoption noenhanced\n";
  g << "set output " << quoted(output.string()) << "\n";
  if (!title.empty()) g << "set title " << quoted(one_line(title)) << "\n";
  g << "unset key\nunset border\nunset tics\n"
    << "set lmargin at screen 0\nset rmargin at screen 1\nset bmargin at screen 0\n"
    << "set tmargin at screen " << static_cast<double>(height - title_px) / height << "\n"
    << "set xrange [0:" << cols << "]\nset yrange [" << rows << ":0]\n";
}

void write_squares(std::ostringstream& g, const GridMap& map, const std::set<int>& goal) {
  const int cols = static_cast<int>(map.num_cols());
  const int rows = static_cast<int>(map.num_rows());
  // Squares: walls light grey, rooms dark, corridors white, doors brown, goals green.
  int object = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const auto n = map.number_at(r, c);
      std::string colour = "#d0d0d0";
      if (n) {
        const Cell& cell = map.cell(*n);
        colour = goal.count(*n)                  ? "#2e8b57"
                 : cell.kind == RegionKind::room ? "#4a4a4a"
                 : cell.kind == RegionKind::door ? "#a0522d"
                                                 : "#ffffff";
      }
      g << "set object " << ++object << " rect from " << c << "," << r << " to " << c + 1 << ","
        << r + 1 << " fc rgb '" << colour
        << "' fs solid 1.0 "
        // Thin lines between free squares only: walls are one flat area (and compress well).
        << (n ? "border lc rgb '#909090' lw 0.5" : "noborder") << " back\n";
    }
  // Markers: a blue disc in the lower right of their square.
  for (const Cell& cell : map.cells())
    if (cell.marker != 0)
      g << "set object " << ++object << " circle at " << cell.col + 0.78 << "," << cell.row + 0.78
        << " size 0.16 fc rgb '#1f6fd0' fs solid 1.0 noborder front\n";
}

void write_walls(std::ostringstream& g, const GridMap& map) {
  // Walls: a thick line on every side between a free square and a wall square.
  g << "$walls << EOD\n";
  for (const Cell& cell : map.cells()) {
    const int r = cell.row, c = cell.col;
    if (!map.number_at(r - 1, c)) g << c << " " << r << " 1 0\n";
    if (!map.number_at(r + 1, c)) g << c << " " << r + 1 << " 1 0\n";
    if (!map.number_at(r, c - 1)) g << c << " " << r << " 0 1\n";
    if (!map.number_at(r, c + 1)) g << c + 1 << " " << r << " 0 1\n";
  }
  g << "EOD\n";
}

// Cell numbers, door/marker/goal names and policy arrows, each on light and on dark squares.
std::vector<Layer> label_layers(const GridMap& map, const std::set<int>& goal,
                                const CellArrows* arrows, int font, const PictureOptions& options) {
  // Text and arrows come in a light and a dark variant: light on the dark squares.
  const auto dark = [&](const Cell& cell) {
    return cell.kind != RegionKind::corridor || goal.count(cell.number) > 0;
  };
  std::vector<Layer> layers;
  for (const bool on_dark : {false, true}) {
    const std::string suffix = on_dark ? "_light" : "_dark";
    const std::string colour = on_dark ? "white" : "black";
    Layer numbers{
        "$numbers" + suffix,
        "using 1:2:3 with labels left font '," + std::to_string(font) + "' tc rgb '" + colour + "'",
        {},
        true};
    Layer names{"$names" + suffix, numbers.style, {}, true};
    Layer heads{"$arrows" + suffix,
                "using 1:2:3:4 with vectors head filled size 0.18,25 lw 2 lc rgb '" + colour + "'",
                {},
                true};
    for (const Cell& cell : map.cells()) {
      if (dark(cell) != on_dark) continue;
      if (options.numbers) {
        numbers.rows << cell.col + 0.06 << " " << cell.row + 0.2 << " " << cell.number << "\n";
        numbers.empty = false;
      }
      std::string label;
      if (cell.door != 0) label = "d" + std::to_string(cell.door);
      if (cell.marker != 0) label = "m" + std::to_string(cell.marker);
      if (goal.count(cell.number)) label = "G";
      if (!label.empty()) {
        names.rows << cell.col + 0.06 << " " << cell.row + 0.86 << " " << label << "\n";
        names.empty = false;
      }
      double dx = 0, dy = 0;
      switch (arrows ? arrows->at(cell.number) : Direction::none) {
        case Direction::north:
          dy = -1;
          break;
        case Direction::east:
          dx = 1;
          break;
        case Direction::south:
          dy = 1;
          break;
        case Direction::west:
          dx = -1;
          break;
        case Direction::none:
        case Direction::goal:
          continue;
      }
      const double half = 0.3;
      heads.rows << cell.col + 0.5 - dx * half << " " << cell.row + 0.5 - dy * half << " "
                 << 2 * dx * half << " " << 2 * dy * half << "\n";
      heads.empty = false;
    }
    layers.push_back(std::move(numbers));
    layers.push_back(std::move(names));
    layers.push_back(std::move(heads));
  }
  return layers;
}

}  // namespace

std::string gnuplot_script(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                           const std::filesystem::path& output, const std::string& title,
                           const PictureOptions& options) {
  const std::set<int> goal = checked_goals(map, goals, arrows);
  if (options.pixels_per_cell < 8)
    throw std::invalid_argument("pixels_per_cell must be at least 8");
  const int cols = static_cast<int>(map.num_cols());
  const int rows = static_cast<int>(map.num_rows());
  const int title_px = title.empty() ? 0 : 3 * options.pixels_per_cell / 2;
  const int width = cols * options.pixels_per_cell;
  const int height = rows * options.pixels_per_cell + title_px;
  const int font = std::max(5, options.pixels_per_cell / 5);

  std::ostringstream g;
  g << "# Drawn by rmdp::navigation::gnuplot_script: one square per map cell, x = column, y = row "
       "(downwards).\n";
  write_terminal(g, width, height, font, options);
  write_axes(g, output, title, cols, rows, height, title_px);
  write_squares(g, map, goal);
  write_walls(g, map);
  const std::vector<Layer> layers = label_layers(map, goal, arrows, font, options);
  for (const Layer& layer : layers)
    if (!layer.empty) g << layer.name << " << EOD\n" << layer.rows.str() << "EOD\n";

  // An empty data block would only make gnuplot warn; leaving it out of the plot keeps its log
  // clean.
  g << "plot $walls using 1:2:3:4 with vectors nohead lw "
    << std::max(2, options.pixels_per_cell / 10) << " lc rgb 'black'";
  for (const Layer& layer : layers)
    if (!layer.empty) g << ", \\\n  " << layer.name << " " << layer.style;
  g << "\nunset output\n";
  return g.str();
}

void write_gnuplot_image(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                         const std::filesystem::path& path, const std::string& title,
                         const PictureOptions& options) {
  const auto fail = [&](const std::string& reason) -> void {
    throw Error("cannot write \"" + path.string() + "\": " + reason);
  };
  TemporaryFiles temporaries;
  const std::string image = temporary_beside(path, "");
  const std::string script_path = temporary_beside(path, ".gp");
  temporaries.paths = {image, script_path};

  {
    std::ofstream script(script_path, std::ios::binary | std::ios::trunc);
    if (!script) fail("cannot create \"" + script_path + "\": " + std::strerror(errno));
    script << gnuplot_script(map, goals, arrows, image, title, options);
    script.close();
    if (!script) fail("cannot write \"" + script_path + "\"");
  }

  const std::optional<ProgramOutput> drawn = run_program({options.gnuplot, script_path});
  if (!drawn)
    fail("the program '" + options.gnuplot +
         "' was not found in PATH; pictures need gnuplot (Debian: apt-get install gnuplot-nox)");
  std::string log = drawn->output + drawn->messages;
  while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
  if (drawn->status != 0) {
    const std::string how =
        drawn->status > 128 ? "a signal" : "exit status " + std::to_string(drawn->status);
    fail("gnuplot failed (" + how + ")" + (log.empty() ? std::string() : ": " + log));
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(image, ec);
  if (ec || size == 0)
    fail("gnuplot wrote no picture" + (log.empty() ? std::string() : ": " + log));
  std::filesystem::rename(image, path, ec);
  if (ec) fail("cannot rename \"" + image + "\" to it: " + ec.message());
}

void write_gnuplot_png(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                       const std::filesystem::path& path, const std::string& title) {
  write_gnuplot_image(map, goals, arrows, path, title, PictureOptions{});
}

void write_gnuplot_svg(const GridMap& map, std::span<const int> goals, const CellArrows* arrows,
                       const std::filesystem::path& path, const std::string& title) {
  PictureOptions options;
  options.format = ImageFormat::svg;
  write_gnuplot_image(map, goals, arrows, path, title, options);
}

}  // namespace rmdp::navigation
