// rmdp::navigation's map reader: the shipped map and broken ones, states to cells.

#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

#include "navigation_fixture.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using namespace rmdp::test;
namespace fs = std::filesystem;

namespace {

std::string parse_error(const std::string& text) {
  try {
    navigation::GridMap::parse(text, "bad.map");
  } catch (const navigation::MapError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE(
    "load_map reads the shipped map: 184 cells, rooms, corridors, doors and markers as documented",
    "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  CHECK(map.num_rows() == 17);
  CHECK(map.num_cols() == 21);
  REQUIRE(map.num_cells() == 184);
  for (const int g : paper_goals) {
    INFO("goal " << g);
    CHECK(map.cell(g).kind == navigation::RegionKind::room);
  }
  // docs/navigation.md: cell 1 is the top-left cell of room A, doors d1 = 49, d5 = 72 (room E),
  // d6 = 105 (room G), d11 = 147, markers m1 = 53, m11 = 89, m22 = 144.
  CHECK(map.cell(1).row == 1);
  CHECK(map.cell(1).col == 1);
  CHECK(map.cell(1).symbol == 'A');
  CHECK(map.cell(1).region == 1);
  const std::pair<int, int> doors[] = {{1, 49}, {2, 50}, {5, 72}, {6, 105}, {7, 123}, {11, 147}};
  for (const auto& [d, n] : doors) {
    INFO("door d" << d);
    CHECK(map.cell(n).kind == navigation::RegionKind::door);
    CHECK(map.cell(n).door == d);
  }
  CHECK(map.cell(72).region == 5);   // d5 belongs to room E
  CHECK(map.cell(123).region == 5);  // and so does d7
  CHECK(map.cell(105).region == 7);  // d6 to room G
  const std::pair<int, int> markers[] = {{1, 53},   {2, 55},   {11, 89},
                                         {12, 122}, {13, 126}, {22, 144}};
  for (const auto& [m, n] : markers) {
    INFO("marker m" << m);
    CHECK(map.cell(n).marker == m);
    CHECK(map.cell(n).kind == navigation::RegionKind::corridor);
  }
  CHECK(map.cell(71).region == 2);   // the marker '2' at the corner stands in corridor c2
  CHECK(map.cell(54).region == 1);   // 'a'
  CHECK(map.cell(127).region == 3);  // 'c'
  int door_count = 0, marker_count = 0;
  for (const navigation::Cell& c : map.cells())
    door_count += c.door != 0, marker_count += c.marker != 0;
  CHECK(door_count == 11);
  CHECK(marker_count == 22);

  CHECK_FALSE(map.number_at(0, 0).has_value());
  CHECK_FALSE(map.number_at(-1, 3).has_value());
  CHECK_FALSE(map.number_at(1, 21).has_value());
  CHECK(map.number_at(4, 3) == 49);
  CHECK(map.neighbours(49) == std::vector<int>{35, 55});  // north into room A, south onto marker m2
  CHECK(map.neighbours(1) == std::vector<int>{2, 17});
  CHECK_THROWS_AS(map.cell(0), std::out_of_range);
  CHECK_THROWS_AS(map.cell(185), std::out_of_range);
}

TEST_CASE("load_map rejects malformed maps with the file and line", "[navigation]") {
  const std::string head = "map_rows([\n";
  // Rows on lines 2..5.
  CHECK_THAT(
      parse_error(head + "\"#####\",\n\"#AA#\",\n\"#####\"\n]).\n"),
      Catch::Matchers::StartsWith("bad.map:3: error: row 1 has 4 characters, the first row 5"));
  CHECK_THAT(parse_error(head + "\"#####\",\n\"#A?A#\",\n\"#####\"\n]).\n"),
             Catch::Matchers::StartsWith("bad.map:3: error: unknown character '?' in column 2"));
  CHECK_THAT(parse_error(head + "\"#####\",\n\"#AAa\",\n\"#####\"\n]).\n"),
             Catch::Matchers::StartsWith("bad.map:3: error: row 1 has 4"));
  CHECK_THAT(parse_error(head + "\"#####\",\n\"#AAAA\",\n\"#####\"\n]).\n"),
             Catch::Matchers::StartsWith("bad.map:3: error: the border must be wall"));
  // A door between two rooms, and one that opens onto no corridor.
  CHECK_THAT(parse_error(head + "\"#######\",\n\"#AA+BB#\",\n\"#######\"\n]).\n"),
             Catch::Matchers::StartsWith(
                 "bad.map:3: error: the door in column 3 (cell 3) touches 2 rooms and 0"));
  CHECK_THAT(parse_error(head + "\"#####\",\n\"#AA+#\",\n\"#####\"\n]).\n"),
             Catch::Matchers::Contains("touches 1 rooms and 0 corridor cells"));
  CHECK_THAT(parse_error(head + "\"#####\",\n\"#AAA#\n]).\n"),
             Catch::Matchers::StartsWith("bad.map:3: error: a map row without its closing"));
  CHECK_THAT(parse_error("map_rows([]).\n"),
             Catch::Matchers::StartsWith("bad.map: error: no map rows"));
  // A well-formed tiny map parses (so the errors above come from what they name).
  CHECK(navigation::GridMap::parse(head + "\"######\",\n\"#AA+a#\",\n\"######\"\n]).\n", "ok.map")
            .num_cells() == 4);

  std::string message;
  try {
    navigation::load_map("no-such-dir/none.map");
  } catch (const navigation::MapError& e) {
    message = e.what();
  }
  CHECK(message == "no-such-dir/none.map: error: cannot read the map file");
}

TEST_CASE("cells_of_states maps every navigation state to its cell, one state per cell",
          "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4);
  const std::vector<int> cells = navigation::cells_of_states(task.model, map);
  REQUIRE(cells.size() == 184);
  CHECK(std::set<int>(cells.begin(), cells.end()).size() == 184);
  for (rmdp::StateId s = 0; s < task.model.num_states(); ++s) {
    INFO("state " << s);
    CHECK(task.model.is_goal(s) == (cells[s] == 4));
  }

  // A model whose at/1 names no map cell: the corridor domain of the CLI tests (cells c1 .. c3).
  const domain::CompiledTask corridor = domain::compile(
      domain::load_domain(
          (source_dir / "tests" / "5_applications" / "cli" / "data" / "corridor.rmdp").string()),
      {});
  std::string message;
  try {
    navigation::cells_of_states(corridor.model, map);
  } catch (const navigation::MapError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains("which is not a cell of the map (1 .. 184)"));
}
