// The navigation map coloured by abstract state: each cell's σ as users number them, the text map
// with its glyphs, colours and legend.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "navigation_fixture.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/navigation/abstract_cells.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"

using namespace rmdp;
using namespace rmdp::test;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("sigmas_of gives every cell the σ of its state, numbered from 1", "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4);
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const std::vector<int> cells = navigation::cells_of_states(task.model, map);
  const navigation::CellSigmas sigmas = navigation::sigmas_of(map, a, cells);

  REQUIRE(sigmas.sigma.size() == map.num_cells());
  REQUIRE(sigmas.names.size() == a.num_abstract_states());
  for (StateId s = 0; s < task.model.num_states(); ++s)
    CHECK(sigmas.at(cells[s]) == static_cast<int>(a.sigma_of(s)) + 1);
  std::size_t counted = 0;
  for (std::size_t k = 1; k <= sigmas.names.size(); ++k) {
    CHECK(sigmas.names[k - 1] == a.state_name(static_cast<abstraction::AbstractStateId>(k - 1)));
    CHECK(sigmas.cells_in(static_cast<int>(k)) ==
          a.members(static_cast<abstraction::AbstractStateId>(k - 1)).size());
    counted += sigmas.cells_in(static_cast<int>(k));
  }
  CHECK(counted == map.num_cells());  // one state per cell: no cell is mixed or empty

  // Two states on one cell in different σ make that cell mixed.
  std::vector<int> doubled = cells;
  StateId other = 0;
  while (a.sigma_of(other) == a.sigma_of(0)) ++other;
  doubled[other] = cells[0];
  const navigation::CellSigmas mixed = navigation::sigmas_of(map, a, doubled);
  CHECK(mixed.at(cells[0]) == navigation::CellSigmas::mixed);
  CHECK(mixed.at(cells[other]) == navigation::CellSigmas::no_state);

  CHECK_THROWS_AS(navigation::sigmas_of(map, a, std::vector<int>(3, 1)), std::invalid_argument);
  doubled[0] = 0;
  CHECK_THROWS_AS(navigation::sigmas_of(map, a, doubled), std::invalid_argument);
}

TEST_CASE("glyphs and colours tell the σ apart", "[navigation]") {
  CHECK(navigation::sigma_glyph(1) == '1');
  CHECK(navigation::sigma_glyph(9) == '9');
  CHECK(navigation::sigma_glyph(10) == 'a');
  CHECK(navigation::sigma_glyph(35) == 'z');
  CHECK(navigation::sigma_glyph(36) == 'A');
  CHECK(navigation::sigma_glyph(61) == 'Z');
  CHECK(navigation::sigma_glyph(62) == '?');
  CHECK(navigation::sigma_glyph(navigation::CellSigmas::mixed) == '*');
  CHECK(navigation::sigma_glyph(navigation::CellSigmas::no_state) == '#');
  std::vector<std::string> colours;
  for (int k = 1; k <= 24; ++k) colours.push_back(navigation::sigma_colour(k));
  std::sort(colours.begin(), colours.end());
  CHECK(std::unique(colours.begin(), colours.end()) == colours.end());  // 24 different colours
  CHECK(navigation::sigma_colour(25) == navigation::sigma_colour(1));
  CHECK(navigation::is_light_colour("#ffffff"));
  CHECK(!navigation::is_light_colour("#000000"));
}

TEST_CASE("render_sigmas_ascii draws each cell's glyph, the legend names each σ", "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4);
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const std::vector<int> cells = navigation::cells_of_states(task.model, map);
  const navigation::CellSigmas sigmas = navigation::sigmas_of(map, a, cells);

  // Plain view: the map's shape, walls where the plain map has them, each cell its σ's glyph.
  const std::vector<std::string> plain = lines_of(navigation::render_sigmas_ascii(map, sigmas));
  const std::vector<std::string> walls = lines_of(navigation::render_ascii(map, {}));
  REQUIRE(plain.size() == map.num_rows());
  for (std::size_t r = 0; r < map.num_rows(); ++r) {
    REQUIRE(plain[r].size() == map.num_cols());
    for (std::size_t c = 0; c < map.num_cols(); ++c) {
      const auto n = map.number_at(static_cast<int>(r), static_cast<int>(c));
      CHECK(plain[r][c] == (n ? navigation::sigma_glyph(sigmas.at(*n)) : '#'));
      CHECK((plain[r][c] == '#') == (walls[r][c] == '#'));
    }
  }

  // Number view: four characters a square, the σ number right-aligned.
  const std::vector<std::string> numbers =
      lines_of(navigation::render_sigmas_ascii(map, sigmas, true));
  const navigation::Cell& first = map.cell(1);
  REQUIRE(numbers.size() == map.num_rows());
  CHECK(numbers[first.row].size() == 4 * map.num_cols());
  char field[8];
  std::snprintf(field, sizeof field, "%4d", sigmas.at(1));
  CHECK(numbers[first.row].substr(4 * first.col, 4) == field);
  CHECK(numbers[0].substr(0, 4) == " ###");

  // Colours: a 24-bit background on every free square, reset before each wall and line end.
  const std::string coloured = navigation::render_sigmas_ascii(map, sigmas, false, true);
  CHECK_THAT(coloured, Catch::Matchers::Contains("\x1b[48;2;"));
  // Without its escapes, the coloured map is the plain one; walls and line ends are uncoloured.
  std::string stripped;
  bool active = false;
  for (std::size_t i = 0; i < coloured.size(); ++i) {
    if (coloured[i] == '\x1b') {
      const std::size_t end = coloured.find('m', i);
      REQUIRE(end != std::string::npos);
      active = coloured.compare(i, 4, "\x1b[0m") != 0;
      i = end;
      continue;
    }
    if (coloured[i] == '#' || coloured[i] == '\n') CHECK(!active);
    stripped += coloured[i];
  }
  CHECK(stripped == navigation::render_sigmas_ascii(map, sigmas));
  CHECK(plain[0].find('\x1b') == std::string::npos);  // no colour unless asked

  // The legend: one line per σ with a cell, glyph, number, canonical form and size, in order.
  const std::vector<std::string> legend = lines_of(navigation::sigma_legend(sigmas));
  REQUIRE(legend.size() == a.num_abstract_states());
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    const std::size_t n = sigmas.cells_in(k);
    CHECK(legend[i] == std::string("  ") + navigation::sigma_glyph(k) + "  σ" + std::to_string(k) +
                           " = " + sigmas.names[i] + "  (" + std::to_string(n) +
                           (n == 1 ? " cell)" : " cells)"));
  }
  CHECK_THAT(navigation::sigma_legend(sigmas, true), Catch::Matchers::Contains("\x1b[0m  σ1 = "));

  navigation::CellSigmas wrong = sigmas;
  wrong.sigma.pop_back();
  CHECK_THROWS_AS(navigation::render_sigmas_ascii(map, wrong), std::invalid_argument);
}
