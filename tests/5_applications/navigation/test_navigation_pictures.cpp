// rmdp::navigation: the map reader on the shipped map and on broken ones, states to cells, the
// grounding of abstract policies, arrows of the optimal policy (they lead to the goal), the ASCII
// views (against docs/navigation.md's table) and the gnuplot pictures.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using navigation::Direction;
namespace fs = std::filesystem;
using rmdp::test::read_text;

namespace {

const fs::path source_dir{RMDP_SOURCE_DIR};
const fs::path navigation_path = source_dir / "domains" / "navigation.rmdp";
const fs::path map_path = source_dir / "domains" / "navigation.map";

domain::CompiledTask compile_goal(int goal, const std::string& slip = "p0") {
  return domain::compile(domain::load_domain(navigation_path.string()),
                         {{"goal", std::to_string(goal)}, {"slip", slip}});
}

/// A fresh empty folder under the temporary directory, removed at the end of the test.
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

std::string parse_error(const std::string& text) {
  try {
    navigation::GridMap::parse(text, "bad.map");
  } catch (const navigation::MapError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

bool gnuplot_available() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

const int paper_goals[] = {4, 12, 81, 95, 181};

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

TEST_CASE(
    "the optimal policy's arrows point to free neighbours and lead to the goal from every cell",
    "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  for (const int goal : paper_goals)
    for (const char* slip : {"p0", "p10"}) {
      INFO("goal " << goal << ", slip " << slip);
      const domain::CompiledTask task = compile_goal(goal, slip);
      const std::vector<int> cells = navigation::cells_of_states(task.model, map);
      const eval::ValueIterationResult vi = eval::value_iteration(task.model);
      const navigation::CellArrows arrows =
          navigation::arrows_of(map, task.model, cells, navigation::optimal_policy(task.model, vi));
      REQUIRE(arrows.direction.size() == 184);
      for (int n = 1; n <= 184; ++n) {
        INFO("cell " << n);
        if (n == goal) {
          CHECK(arrows.at(n) == Direction::goal);
          continue;
        }
        REQUIRE(arrows.at(n) != Direction::none);
        REQUIRE(arrows.at(n) != Direction::goal);
        REQUIRE(navigation::neighbour_in(map, n, arrows.at(n)).has_value());
      }
      // Following the arrows: at most 183 steps, since a walk that revisits a cell loops forever.
      for (int start = 1; start <= 184; ++start) {
        int n = start, steps = 0;
        while (n != goal && steps <= 184)
          n = *navigation::neighbour_in(map, n, arrows.at(n)), ++steps;
        INFO("from cell " << start);
        CHECK(n == goal);
      }
    }
}

TEST_CASE("an arrow is the most probable next cell, and staying put draws none", "[navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4, "p50");
  const model::TabularRmdp& model = task.model;
  const std::vector<int> cells = navigation::cells_of_states(model, map);
  const eval::ValueIterationResult vi = eval::value_iteration(model);
  const navigation::CellArrows optimal =
      navigation::arrows_of(map, model, cells, navigation::optimal_policy(model, vi));
  // With a slip of 50% an optimal action with one target cell moves there or stays with probability
  // 1/2 each: the move is drawn. One with two target cells stays with 1/2 and moves to each with
  // 1/4: staying is the most probable next cell, and none is drawn.
  std::size_t single = 0, split = 0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    const auto outcomes = model.outcomes(model.pair_index(s, vi.policy[s]));
    INFO("cell " << cells[s] << ", " << outcomes.size() << " outcomes");
    REQUIRE(outcomes.size() >= 2);
    if (outcomes.size() == 2) {
      const int moved = cells[outcomes[0].state] == cells[s] ? cells[outcomes[1].state]
                                                             : cells[outcomes[0].state];
      CHECK(navigation::neighbour_in(map, cells[s], optimal.at(cells[s])) == moved);
      ++single;
    } else {
      CHECK(optimal.at(cells[s]) == Direction::none);
      ++split;
    }
  }
  CHECK(single > 0);
  CHECK(single + split == 183);
  // A policy that puts no mass anywhere draws nothing; a wrongly sized policy is rejected.
  navigation::GroundPolicy empty;
  empty.probabilities.resize(model.num_states());
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    empty.probabilities[s].assign(model.allowed_actions(s).size(), 0.0);
  const navigation::CellArrows none = navigation::arrows_of(map, model, cells, empty);
  CHECK(std::count(none.direction.begin(), none.direction.end(), Direction::none) == 183);
  CHECK(none.at(4) == Direction::goal);
  empty.probabilities.pop_back();
  CHECK_THROWS_AS(navigation::arrows_of(map, model, cells, empty), std::invalid_argument);
}

TEST_CASE(
    "grounded_abstract_policy: uniform over A_alpha ∩ A^s of the greedy alphas, else over A^s",
    "[navigation]") {
  const domain::CompiledTask task = compile_goal(4);
  const model::TabularRmdp& model = task.model;
  const abstraction::Abstraction a = abstraction::abstract_task(task);

  // A policy file of this task in which each sigma's greedy alpha is its first abstract action.
  learn::QFunction q(a.num_abstract_states(), a.num_abstract_actions());
  for (abstraction::AbstractStateId sigma = 0; sigma < a.num_abstract_states(); ++sigma)
    if (!a.abstract_actions(sigma).empty()) q(sigma, a.abstract_actions(sigma).front()) = 1.0;
  transfer::AbstractPolicyRecord record =
      transfer::make_policy_record(a, q, task.domain_name, task.parameters);
  // In rooms the policy goes to a marker, which no room cell can see: every room state falls back
  // to A^s. (Every abstract action of a navigation sigma is instantiable in all its members.)
  std::string marker_action;
  for (abstraction::AbstractActionId alpha = 0; alpha < a.num_abstract_actions(); ++alpha)
    if (a.action_name(alpha).starts_with("goToMarkerAppGoal")) marker_action = a.action_name(alpha);
  REQUIRE(!marker_action.empty());
  for (transfer::StateEntry& entry : record.states)
    if (entry.state.starts_with("inRoom(")) {
      entry.actions = {{marker_action, 1.0}};
      entry.greedy = {marker_action};
    }
  const agents::PastPolicy past =
      transfer::bind_past_policy(record, a, task.domain_name, "test.policy.json").policy;
  const navigation::GroundPolicy policy = navigation::grounded_abstract_policy(a, past);
  REQUIRE(policy.probabilities.size() == model.num_states());
  std::size_t fallbacks = 0, instantiated = 0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    INFO("state " << s);
    const auto allowed = model.allowed_actions(s);
    const std::vector<double>& p = policy.probabilities[s];
    REQUIRE(p.size() == allowed.size());
    if (model.is_goal(s)) continue;
    CHECK(std::accumulate(p.begin(), p.end(), 0.0) == Approx(1.0));
    const auto greedy = past.greedy(a.sigma_of(s));
    REQUIRE(greedy.size() == 1);
    const auto ground = a.allowed_ground_actions(s, greedy.front());
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      const bool in_ground = std::find(ground.begin(), ground.end(), allowed[k]) != ground.end();
      if (ground.empty())
        CHECK(p[k] == Approx(1.0 / static_cast<double>(allowed.size())));
      else
        CHECK(p[k] == Approx(in_ground ? 1.0 / static_cast<double>(ground.size()) : 0.0));
    }
    ++(ground.empty() ? fallbacks : instantiated);
  }
  CHECK(instantiated > 0);
  CHECK(fallbacks > 0);

  // A policy that knows no sigma acts uniformly over A^s.
  record.states.clear();
  const agents::PastPolicy unknown =
      transfer::bind_past_policy(record, a, task.domain_name, "empty.policy.json").policy;
  const navigation::GroundPolicy uniform = navigation::grounded_abstract_policy(a, unknown);
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    for (const double x : uniform.probabilities[s])
      CHECK(x == Approx(1.0 / static_cast<double>(model.allowed_actions(s).size())));

  // A policy of another domain does not bind.
  record.domain = "corridor";
  CHECK_THROWS_AS(transfer::bind_past_policy(record, a, task.domain_name, "other.policy.json"),
                  transfer::PolicyFileError);
}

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
