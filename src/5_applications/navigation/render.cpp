#include "rmdp/5_applications/navigation/render.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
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
  } else if (options.format == ImageFormat::svg) {
    g << "set terminal svg size " << width << "," << height << " font 'sans," << font + 2 << "'\n";
  } else {
    // 96 pixels to the inch, and the font in points at that scale: the PDF looks like the PNG.
    char size[64];
    std::snprintf(size, sizeof size, "%.2fin,%.2fin", width / 96.0, height / 96.0);
    g << "set terminal pdfcairo size " << size << " font 'sans," << (font + 2) * 0.75 << "'\n";
  }
}

// Where the map goes in the picture: its squares, the title above them, and the legend (if any)
// right of them, all in pixels.
struct Frame {
  int map_width = 0, map_height = 0;  ///< the squares
  int title = 0;                      ///< the title's band above the squares
  int width = 0, height = 0;          ///< the whole picture
};

// Output file, title, and axes that put cell (row, column) at x = column, y = row.
void write_axes(std::ostringstream& g, const std::filesystem::path& output,
                const std::string& title, int cols, int rows, const Frame& frame) {
  // Plain text: room and cell names must not be read as enhanced-text markup.
  g << "set termoption noenhanced\nset encoding utf8\n";
  g << "set output " << quoted(output.string()) << "\n";
  if (!title.empty()) g << "set title " << quoted(one_line(title)) << "\n";
  const double top = static_cast<double>(frame.height - frame.title) / frame.height;
  const double bottom =
      static_cast<double>(frame.height - frame.title - frame.map_height) / frame.height;
  g << "unset key\nunset border\nunset tics\n"
    << "set lmargin at screen 0\nset rmargin at screen "
    << static_cast<double>(frame.map_width) / frame.width << "\nset bmargin at screen " << bottom
    << "\nset tmargin at screen " << top << "\n"
    << "set xrange [0:" << cols << "]\nset yrange [" << rows << ":0]\n";
}

// The legend of a map coloured by abstract state, one entry per σ that has a cell: its titles.
std::vector<std::pair<int, std::string>> legend_entries(const CellSigmas& sigmas) {
  std::vector<std::pair<int, std::string>> out;
  for (std::size_t i = 0; i < sigmas.names.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    if (sigmas.cells_in(k) > 0)
      out.emplace_back(k, "σ" + std::to_string(k) + " = " + one_line(sigmas.names[i]));
  }
  if (sigmas.cells_in(CellSigmas::mixed) > 0)
    out.emplace_back(CellSigmas::mixed, "* more than one σ");
  return out;
}

// Characters, not bytes: σ and ∧ take one place each.
std::size_t characters(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text)
    if ((static_cast<unsigned char>(c) & 0xc0) != 0x80) ++n;
  return n;
}

// One line of the legend: the first of an entry shows σ's colour, the others continue its text.
struct LegendLine {
  int sigma = 0;  ///< the σ whose colour box starts this line; 0 on a continuation
  std::string text;
};

// The entries' titles broken before a ` ∧ ` once a line would pass `width` characters: a
// canonical form of ten atoms would otherwise make the legend wider than the map.
std::vector<LegendLine> legend_lines(const std::vector<std::pair<int, std::string>>& entries,
                                     std::size_t width) {
  static const std::string conjunction = " ∧ ";
  std::vector<LegendLine> out;
  for (const auto& [k, title] : entries) {
    LegendLine line{k, ""};
    std::size_t from = 0;
    while (from < title.size()) {
      std::size_t next = title.find(conjunction, from + 1);
      if (next == std::string::npos) next = title.size();
      const std::string piece = title.substr(from, next - from);
      if (!line.text.empty() && characters(line.text) + characters(piece) > width) {
        out.push_back(line);
        line = {0, "    " + piece.substr(1)};  // the continuation starts with `∧ `
      } else {
        line.text += piece;
      }
      from = next;
    }
    out.push_back(line);
  }
  return out;
}

// The legend right of the squares, in screen coordinates: a box of each σ's colour and its title.
// Its size in pixels is legend_size().
struct LegendMetrics {
  int line = 0, box = 0, gap = 0, char_width = 0;
};

LegendMetrics legend_metrics(int font) {
  const int key_font = font + 2;
  return {key_font * 3 / 2 + 1, key_font, key_font / 2 + 4, key_font * 2 / 3 + 1};
}

std::pair<int, int> legend_size(const std::vector<LegendLine>& lines, int font) {
  const LegendMetrics m = legend_metrics(font);
  std::size_t longest = 0;
  for (const LegendLine& line : lines) longest = std::max(longest, characters(line.text));
  return {4 * m.gap + m.box + static_cast<int>(longest) * m.char_width,
          static_cast<int>(lines.size() + 2) * m.line};
}

void write_legend(std::ostringstream& g, const std::vector<LegendLine>& lines, const Frame& frame,
                  int font) {
  const LegendMetrics m = legend_metrics(font);
  const auto x = [&](int px) { return static_cast<double>(px) / frame.width; };
  const auto y = [&](int px) { return static_cast<double>(frame.height - px) / frame.height; };
  const int left = frame.map_width + m.gap;
  int top = frame.title + m.line / 2;
  int object = 100000;  // above the squares' numbers
  for (const LegendLine& line : lines) {
    if (line.sigma != 0)
      g << "set object " << ++object << " rect from screen " << x(left) << "," << y(top + 2)
        << " to screen " << x(left + m.box) << "," << y(top + 2 + m.box) << " fc rgb '"
        << sigma_colour(line.sigma) << "' fs solid 1.0 border lc rgb '#606060'\n";
    g << "set label " << quoted(line.text) << " at screen " << x(left + m.box + m.gap) << ","
      << y(top + m.box - 1) << " left font '," << font + 2 << "'\n";
    top += m.line;
  }
}

void write_squares(std::ostringstream& g, const GridMap& map, const std::set<int>& goal,
                   const CellSigmas* sigmas) {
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
        colour = sigmas                          ? sigma_colour(sigmas->at(*n))
                 : goal.count(*n)                ? "#2e8b57"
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
  const CellSigmas* sigmas = options.abstraction;
  const auto dark = [&](const Cell& cell) {
    if (sigmas) return !is_light_colour(sigma_colour(sigmas->at(cell.number)));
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
    Layer sigma_numbers{"$sigmas" + suffix,
                        "using 1:2:3 with labels center font '," + std::to_string(font + 3) +
                            "' tc rgb '" + colour + "'",
                        {},
                        true};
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
      if (sigmas) {
        const int k = sigmas->at(cell.number);
        sigma_numbers.rows << cell.col + 0.5 << " " << cell.row + 0.55 << " "
                           << (k == CellSigmas::mixed ? std::string("*") : std::to_string(k))
                           << "\n";
        sigma_numbers.empty = false;
      }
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
    layers.push_back(std::move(sigma_numbers));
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
  if (options.abstraction && options.abstraction->sigma.size() != map.num_cells())
    throw std::invalid_argument("the abstract states of " +
                                std::to_string(options.abstraction->sigma.size()) +
                                " cells do not fit a map of " + std::to_string(map.num_cells()));
  const int cols = static_cast<int>(map.num_cols());
  const int rows = static_cast<int>(map.num_rows());
  const int font = std::max(5, options.pixels_per_cell / 5);
  Frame frame;
  frame.map_width = cols * options.pixels_per_cell;
  frame.map_height = rows * options.pixels_per_cell;
  frame.title = title.empty() ? 0 : 3 * options.pixels_per_cell / 2;
  frame.width = frame.map_width;
  frame.height = frame.map_height + frame.title;
  std::vector<LegendLine> legend;
  if (options.abstraction) {
    legend = legend_lines(legend_entries(*options.abstraction), 64);
    const auto [legend_width, legend_height] = legend_size(legend, font);
    frame.width += legend_width;
    frame.height = std::max(frame.height, legend_height + frame.title);
  }

  std::ostringstream g;
  g << "# Drawn by rmdp::navigation::gnuplot_script: one square per map cell, x = column, y = row "
       "(downwards).\n";
  write_terminal(g, frame.width, frame.height, font, options);
  write_axes(g, output, title, cols, rows, frame);
  write_squares(g, map, goal, options.abstraction);
  write_walls(g, map);
  const std::vector<Layer> layers = label_layers(map, goal, arrows, font, options);
  for (const Layer& layer : layers)
    if (!layer.empty) g << layer.name << " << EOD\n" << layer.rows.str() << "EOD\n";

  // An empty data block would only make gnuplot warn; leaving it out of the plot keeps its log
  // clean.
  std::ostringstream plot;
  plot << "plot $walls using 1:2:3:4 with vectors nohead lw "
       << std::max(2, options.pixels_per_cell / 10) << " lc rgb 'black'";
  for (const Layer& layer : layers)
    if (!layer.empty) plot << ", \\\n  " << layer.name << " " << layer.style;
  if (!legend.empty()) write_legend(g, legend, frame, font);
  g << plot.str();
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

std::optional<ImageFormat> image_format_of(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".png") return ImageFormat::png;
  if (extension == ".svg") return ImageFormat::svg;
  if (extension == ".pdf") return ImageFormat::pdf;
  return std::nullopt;
}

}  // namespace rmdp::navigation
