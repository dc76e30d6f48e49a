// rmdp::navigation's pictures: the ASCII views (against docs/navigation.md's table) and the
// gnuplot pictures.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "navigation_fixture.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using namespace rmdp::test;
using navigation::Direction;
namespace fs = std::filesystem;
using rmdp::test::read_text;

namespace {

struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const std::string& name)
      : path(fs::temp_directory_path() / ("rmdp-test-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

bool gnuplot_available() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

}  // namespace

TEST_CASE(
    "render_ascii: the map, its goal and the arrows, and docs/navigation.md's cell-number table",
    "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const std::vector<int> goal{4};

  std::string plain;
  for (const std::string& row : map.rows()) plain += row + "\n";
  CHECK(navigation::render_ascii(map, {}) == plain);

  const std::vector<std::string> with_goal = lines_of(navigation::render_ascii(map, goal));
  REQUIRE(with_goal.size() == 17);
  for (const std::string& line : with_goal) CHECK(line.size() == 21);
  CHECK(with_goal[1] == "#AAAG#BBBB#CCCC#DDDD#");
  CHECK(std::count(with_goal[1].begin(), with_goal[1].end(), 'G') == 1);

  // The number view without a goal is exactly the table of docs/navigation.md.
  const std::string docs = read_text(source_dir / "docs" / "navigation.md");
  const auto table_at = docs.find("Cell numbers (row-major");
  REQUIRE(table_at != std::string::npos);
  const auto begin = docs.find("```text\n", table_at) + 8;
  const auto end = docs.find("```", begin);
  CHECK(navigation::render_ascii(map, {}, nullptr, true) == docs.substr(begin, end - begin));

  const domain::CompiledTask task = compile_goal(4);
  const std::vector<int> cells = navigation::cells_of_states(task.model, map);
  const navigation::CellArrows arrows = navigation::arrows_of(
      map, task.model, cells,
      navigation::optimal_policy(task.model, eval::value_iteration(task.model)));
  const std::string drawn = navigation::render_ascii(map, goal, &arrows);
  std::cout << drawn;
  const std::vector<std::string> lines = lines_of(drawn);
  REQUIRE(lines.size() == 17);
  std::size_t arrow_marks = 0, goals = 0, letters = 0;
  for (const std::string& line : lines) {
    CHECK(line.size() == 21);
    for (const char c : line) {
      arrow_marks += c == '^' || c == '>' || c == 'v' || c == '<';
      goals += c == 'G';
      letters += std::isalnum(static_cast<unsigned char>(c)) && c != 'G' && c != 'v';
    }
  }
  CHECK(arrow_marks == 183);
  CHECK(goals == 1);
  CHECK(letters == 0);
  CHECK(lines[4][3] == '^');  // door d1 (cell 49) leads up into room A, the goal's room
  CHECK(lines[1][3] == '>');  // cell 3, west of the goal

  const std::vector<std::string> numbered =
      lines_of(navigation::render_ascii(map, goal, &arrows, true));
  REQUIRE(numbered.size() == 17);
  for (const std::string& line : numbered) CHECK(line.size() == 21 * 5);
  CHECK(numbered[1].substr(0, 25) ==
        " ####   1>   2>   3>   4G");  // wall, cells 1..3 east, the goal

  CHECK_THROWS_AS(navigation::render_ascii(map, std::vector<int>{185}), std::invalid_argument);
  navigation::CellArrows short_arrows;
  short_arrows.direction.resize(3);
  CHECK_THROWS_AS(navigation::render_ascii(map, goal, &short_arrows), std::invalid_argument);
}

TEST_CASE("gnuplot_script draws every square, quotes its strings and picks a terminal",
          "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const std::vector<int> goal{4};
  const std::string script =
      navigation::gnuplot_script(map, goal, nullptr, "out dir/it's.png", "goal 'four'");
  CHECK_THAT(script, Catch::Matchers::Contains("set output 'out dir/it''s.png'\n"));
  CHECK_THAT(script, Catch::Matchers::Contains("set title 'goal ''four'''\n"));
  CHECK_THAT(script, Catch::Matchers::Contains("strstrt(GPVAL_TERMINALS, 'pngcairo')"));
  CHECK_THAT(script, Catch::Matchers::Contains("set terminal pngcairo size 672,592"));
  CHECK_THAT(script, Catch::Matchers::Contains("set object 357 rect"));  // 17 x 21 squares
  CHECK_THAT(script, !Catch::Matchers::Contains("set object 358 rect"));
  CHECK_THAT(script, !Catch::Matchers::Contains("$arrows"));  // no policy, no arrows
  navigation::PictureOptions svg;
  svg.format = navigation::ImageFormat::svg;
  CHECK_THAT(navigation::gnuplot_script(map, goal, nullptr, "x.svg", "", svg),
             Catch::Matchers::Contains("set terminal svg size 672,544"));
  CHECK_THROWS_AS(navigation::gnuplot_script(map, goal, nullptr, "bad\nname.png", "t"),
                  std::invalid_argument);
}

TEST_CASE("write_gnuplot_png and _svg write whole pictures, or nothing with a clear error",
          "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const std::vector<int> goal{4};
  ScratchDir dir("navigation-pictures");

  // Without gnuplot (here: a program name that does not exist) the error says what is missing.
  navigation::PictureOptions missing;
  missing.gnuplot = "rmdp-no-such-gnuplot";
  std::string message;
  try {
    navigation::write_gnuplot_image(map, goal, nullptr, dir.path / "map.png", "t", missing);
  } catch (const Error& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains(
                          "map.png\": the program 'rmdp-no-such-gnuplot' was not found in PATH"));
  CHECK(dir.entries().empty());

  // A "gnuplot" that fails: nothing is left behind either.
  navigation::PictureOptions failing;
  failing.gnuplot = "false";
  message.clear();
  try {
    navigation::write_gnuplot_image(map, goal, nullptr, dir.path / "map.png", "t", failing);
  } catch (const Error& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains("gnuplot failed (exit status 1)"));
  CHECK(dir.entries().empty());

  if (!gnuplot_available()) {
    WARN("gnuplot is not installed: the PNG and SVG pictures are not tested");
    return;
  }
  const domain::CompiledTask task = compile_goal(4);
  const std::vector<int> cells = navigation::cells_of_states(task.model, map);
  const navigation::CellArrows arrows = navigation::arrows_of(
      map, task.model, cells,
      navigation::optimal_policy(task.model, eval::value_iteration(task.model)));
  navigation::write_gnuplot_png(map, goal, &arrows, dir.path / "map.png", "navigation goal=4");
  navigation::write_gnuplot_svg(map, goal, &arrows, dir.path / "map.svg", "navigation goal=4");
  CHECK(dir.entries() == std::vector<std::string>{"map.png", "map.svg"});
  const std::string png = read_text(dir.path / "map.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string svg = read_text(dir.path / "map.svg");
  CHECK_THAT(svg, Catch::Matchers::Contains("<svg"));
  CHECK_THAT(svg, Catch::Matchers::Contains("</svg>"));

  // Writing into a folder that does not exist fails before gnuplot runs, naming the target.
  message.clear();
  try {
    navigation::write_gnuplot_png(map, goal, &arrows, dir.path / "no-such-dir" / "map.png", "t");
  } catch (const Error& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains("no-such-dir/map.png\": cannot create"));
}

TEST_CASE("image_format_of reads the format from the extension", "[navigation]") {
  CHECK(navigation::image_format_of("a/map.png") == navigation::ImageFormat::png);
  CHECK(navigation::image_format_of("map.SVG") == navigation::ImageFormat::svg);
  CHECK(navigation::image_format_of("map.pdf") == navigation::ImageFormat::pdf);
  CHECK(!navigation::image_format_of("map.txt"));
  CHECK(!navigation::image_format_of("map"));
}

TEST_CASE("a map coloured by abstract state has its legend right of the squares, also as PDF",
          "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4);
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const navigation::CellSigmas sigmas =
      navigation::sigmas_of(map, a, navigation::cells_of_states(task.model, map));
  const std::vector<int> goal{4};
  navigation::PictureOptions options;
  options.abstraction = &sigmas;
  const std::string script = navigation::gnuplot_script(map, goal, nullptr, "x.png", "t", options);

  // The squares end where the legend begins: every legend label and box lies right of them.
  const std::size_t at = script.find("set rmargin at screen ");
  REQUIRE(at != std::string::npos);
  const double squares_end = std::stod(script.substr(at + 22));
  CHECK(squares_end < 0.75);
  std::size_t labels = 0;
  for (const std::string& line : lines_of(script)) {
    if (line.rfind("set label ", 0) != 0) continue;
    ++labels;
    const std::size_t screen = line.find(" at screen ");
    REQUIRE(screen != std::string::npos);
    CHECK(std::stod(line.substr(screen + 11)) > squares_end);
  }
  CHECK(labels >= a.num_abstract_states());
  CHECK_THAT(script, Catch::Matchers::Contains("set label 'σ1 = " + sigmas.names[0].substr(0, 10)));
  // Cell 1's square has its σ's colour.
  const navigation::Cell& first = map.cell(1);
  CHECK_THAT(script, Catch::Matchers::Contains("rect from " + std::to_string(first.col) + "," +
                                               std::to_string(first.row) + " to " +
                                               std::to_string(first.col + 1) + "," +
                                               std::to_string(first.row + 1) + " fc rgb '" +
                                               navigation::sigma_colour(sigmas.at(1)) + "'"));
  CHECK_THAT(script, Catch::Matchers::Contains("$sigmas_"));

  // PDF: vector, 96 squares of 32 pixels to the inch; the map of 21 columns is 7 inches wide.
  options.abstraction = nullptr;
  options.format = navigation::ImageFormat::pdf;
  CHECK_THAT(navigation::gnuplot_script(map, goal, nullptr, "x.pdf", "", options),
             Catch::Matchers::Contains("set terminal pdfcairo size 7.00in,5.67in"));
  navigation::CellSigmas short_sigmas = sigmas;
  short_sigmas.sigma.resize(3);
  options.abstraction = &short_sigmas;
  CHECK_THROWS_AS(navigation::gnuplot_script(map, goal, nullptr, "x.pdf", "", options),
                  std::invalid_argument);

  if (!gnuplot_available()) {
    WARN("gnuplot is not installed: the PDF picture is not tested");
    return;
  }
  ScratchDir dir("navigation-pdf");
  options.abstraction = &sigmas;
  navigation::write_gnuplot_image(map, goal, nullptr, dir.path / "map.pdf", "t", options);
  const std::string pdf = read_text(dir.path / "map.pdf");
  REQUIRE(pdf.size() > 1000);
  CHECK(pdf.substr(0, 5) == "%PDF-");
  CHECK(dir.entries() == std::vector<std::string>{"map.pdf"});
}
