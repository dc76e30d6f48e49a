// The robot-navigation domain (domains/navigation.rmdp, domains/navigation.map, kb/navigation.pl;
// docs/navigation.md): the map read by rmdp::navigation independently of Prolog and compared with
// what the KB derives from it, the state predicates on hand-checked cells, the abstraction of the
// five tasks of the paper (23..32 abstract states, the paper's sigma_1 and sigma_2, the
// room/corridor action restriction behind "8 abstract actions") and the partition verification for
// goal 4.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
namespace fs = std::filesystem;
using rmdp::test::atom_text;
using rmdp::test::read_text;

namespace {

const fs::path source_dir{RMDP_SOURCE_DIR};
const fs::path navigation_path = source_dir / "domains" / "navigation.rmdp";
const fs::path map_path = source_dir / "domains" / "navigation.map";

/// For each cell, the set of true atoms of its state (at(n) included).
std::map<int, std::set<std::string>> atoms_by_cell(const model::TabularRmdp& model) {
  std::map<int, std::set<std::string>> out;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    std::set<std::string> atoms;
    int cell = 0;
    for (const rmdp::AtomId id : model.state_description(s).atoms()) {
      const model::Atom atom = model.state_atoms().atom(id);
      const std::string text = atom_text(model.vocabulary(), atom);
      if (text.rfind("at(", 0) == 0) cell = std::stoi(text.substr(3));
      atoms.insert(text);
    }
    out[cell] = atoms;
  }
  return out;
}

/// The observed description of a cell: its atoms without at/1, sorted, joined by " ".
std::string description(const std::set<std::string>& atoms) {
  std::string out;
  for (const std::string& a : atoms) {
    if (a.rfind("at(", 0) == 0) continue;
    if (!out.empty()) out += ' ';
    out += a;
  }
  return out;
}

/// The allowed actions of a cell's state with their successors: action -> (cell -> probability).
std::map<std::string, std::map<int, double>> moves_of(const model::TabularRmdp& model, int cell) {
  const auto cell_of = [&](rmdp::StateId s) {
    for (const rmdp::AtomId id : model.state_description(s).atoms()) {
      const std::string text = atom_text(model.vocabulary(), model.state_atoms().atom(id));
      if (text.rfind("at(", 0) == 0) return std::stoi(text.substr(3));
    }
    return 0;
  };
  std::map<std::string, std::map<int, double>> out;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    if (cell_of(s) != cell) continue;
    const auto allowed = model.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      auto& next = out[atom_text(model.vocabulary(),
                                 model.action_atoms().atom(model.action_description(allowed[k])))];
      for (const model::Outcome& o : model.outcomes(model.pair_begin(s) + k))
        next[cell_of(o.state)] += o.probability;
    }
  }
  return out;
}

/// The KB's name of the region a cell belongs to: r<k> (rooms and their doors) or c<k>.
std::string region_name(const navigation::Cell& cell) {
  return (cell.kind == navigation::RegionKind::corridor ? "c" : "r") + std::to_string(cell.region);
}

domain::CompiledTask compile_goal(int goal, const std::string& slip = "p0") {
  return domain::compile(domain::load_domain(navigation_path.string()),
                         {{"goal", std::to_string(goal)}, {"slip", slip}});
}

const int paper_goals[] = {4, 12, 81, 95, 181};

}  // namespace

TEST_CASE(
    "the navigation map: 184 free cells, goals in rooms, doors between a room and a corridor, "
    "connected",
    "[domains][navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  REQUIRE(map.num_cells() == 184);
  for (const int g : paper_goals) {
    INFO("goal " << g);
    CHECK(map.cell(g).kind == navigation::RegionKind::room);  // a room cell, not a door
  }
  int doors = 0;
  std::set<int> markers;  // the corridors that carry markers
  for (const navigation::Cell& cell : map.cells()) {
    if (cell.marker != 0) markers.insert(cell.region);
    if (cell.kind != navigation::RegionKind::door) continue;
    ++doors;
    std::set<int> rooms;
    int corridor_cells = 0;
    for (const int n : map.neighbours(cell.number)) {
      if (map.cell(n).kind == navigation::RegionKind::room) rooms.insert(map.cell(n).region);
      if (map.cell(n).kind == navigation::RegionKind::corridor) ++corridor_cells;
    }
    INFO("door cell " << cell.number);
    CHECK(rooms.size() == 1);
    CHECK(corridor_cells == 1);
  }
  CHECK(doors == 11);
  CHECK(markers.size() == 3);  // markers in each of the three corridors

  std::vector<bool> seen(map.num_cells() + 1, false);
  std::deque<int> queue{1};
  seen[1] = true;
  std::size_t reached = 1;
  while (!queue.empty()) {
    const int n = queue.front();
    queue.pop_front();
    for (const int m : map.neighbours(n))
      if (!seen[m]) {
        seen[m] = true;
        ++reached;
        queue.push_back(m);
      }
  }
  CHECK(reached == 184);
}

TEST_CASE(
    "the navigation KB reads the same map: one state per cell, each in the region the map gives it",
    "[domains][navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const domain::CompiledTask task = compile_goal(4);
  std::cout << "navigation goal=4: compiled " << task.statistics.states << " states, "
            << task.statistics.pairs << " pairs in " << task.statistics.seconds << " s\n";
  const model::TabularRmdp& model = task.model;
  REQUIRE(model.num_states() == 184);
  CHECK(model.discount() == Approx(0.95));
  CHECK(model.horizon() == 500);
  const auto by_cell = atoms_by_cell(model);
  REQUIRE(by_cell.size() == 184);
  const auto b0 = model.initial_distribution();
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    int cell = 0;
    for (const rmdp::AtomId id : model.state_description(s).atoms()) {
      const std::string text = atom_text(model.vocabulary(), model.state_atoms().atom(id));
      if (text.rfind("at(", 0) == 0) cell = std::stoi(text.substr(3));
    }
    REQUIRE(cell >= 1);
    INFO("cell " << cell);
    const std::set<std::string>& atoms = by_cell.at(cell);
    const std::string region = region_name(map.cell(cell));
    const bool room = region[0] == 'r';
    CHECK(atoms.count((room ? "inRoom(" : "inCorridor(") + region + ")") == 1);
    // Markers are seen only outside rooms, empty space only inside.
    const bool marker = std::any_of(atoms.begin(), atoms.end(), [](const std::string& a) {
      return a.rfind("seeMarker", 0) == 0;
    });
    CHECK((room && marker) == false);
    CHECK((!room && atoms.count("seeEmptySpace") == 1) == false);
    CHECK(model.is_goal(s) == (cell == 4));
    CHECK(b0[s] == Approx(cell == 4 ? 0.0 : 1.0 / 183));
    if (!model.is_goal(s)) CHECK(!model.allowed_actions(s).empty());
  }
}

TEST_CASE("the navigation state predicates on hand-checked cells (goal 4)",
          "[domains][navigation]") {
  // Read off the map (docs/navigation.md): the goal 4 is the top-right cell of room A (r1); A's
  // door d1 is cell 49 below A's third column; corridor a (c1) runs below the top rooms with a
  // marker on every odd column (m1 = cell 53 at its west end, m2 = 55, m3 = 57, ...); room E's
  // door d5 (cell 72) opens from the corridor cell 57 (m3) down into E (r5).
  const domain::CompiledTask task = compile_goal(4);
  const auto by_cell = atoms_by_cell(task.model);
  const std::map<int, std::string> expected{
      // room interior near the goal: only empty floor in sight
      {1, "inRoom(r1) nearGoal seeEmptySpace"},
      {4, "inRoom(r1) nearGoal seeEmptySpace"},
      // next to A's door, inside the goal room: door and corridor farther from the goal
      {35, "awayGoal(c1) awayGoal(d1) inRoom(r1) nearGoal seeAdjCorridor(c1) seeDoor(d1)"},
      // two steps from room C's door d3, Manhattan 10 from the goal: the paper's sigma_2
      {27, "appGoal(d3) inRoom(r3) seeDoor(d3)"},
      // two steps from room B's door d2, Manhattan 1 + 4 = 5: the paper's sigma_1
      {23, "appGoal(d2) inRoom(r2) nearGoal seeDoor(d2)"},
      // on E's door cell: the door (half-way to the corridor) and the corridor are nearer
      {72, "appGoal(c1) appGoal(d5) inRoom(r5) seeAdjCorridor(c1) seeDoor(d5)"},
      // the west end of corridor a, on marker m1; m2 two cells east, nearer to the goal
      {53, "appGoal(m2) inCorridor(c1) seeMarkerFar(m2) seeMarkerNext(m1)"},
      // on m3, next to E's door d5: room E and its door are farther, m2 nearer, m4 farther
      {57,
       "appGoal(m2) awayGoal(d5) awayGoal(m4) awayGoal(r5) inCorridor(c1) nearGoal seeAdjRoom(r5) "
       "seeDoor(d5) "
       "seeMarkerFar(m2) seeMarkerFar(m4) seeMarkerNext(m3)"},
      // the east connector b (c2), between markers m12 (cell 122, north) and m22 (cell 144, south)
      {125, "appGoal(m12) awayGoal(m22) inCorridor(c2) seeMarkerNear(m12) seeMarkerNear(m22)"},
  };
  for (const auto& [cell, text] : expected) {
    INFO("cell " << cell);
    CHECK(description(by_cell.at(cell)) == text);
  }
}

TEST_CASE("the navigation KB numbers doors and markers in cell order, as the map format says",
          "[domains][navigation]") {
  const navigation::GridMap map = navigation::load_map(map_path);
  const auto by_cell = atoms_by_cell(compile_goal(81).model);
  int door = 0, marker = 0;
  for (const navigation::Cell& c : map.cells()) {
    const int cell = c.number;
    INFO("cell " << cell);
    // The KB's numbering, counted here from the map's characters, and the reader's must agree.
    if (c.symbol == '+') {
      CHECK(c.door == ++door);
      CHECK(by_cell.at(cell).count("seeDoor(d" + std::to_string(door) + ")") == 1);
    }
    if (c.symbol >= '1' && c.symbol <= '9') {
      CHECK(c.marker == ++marker);
      CHECK(by_cell.at(cell).count("seeMarkerNext(m" + std::to_string(marker) + ")") == 1);
    }
  }
  CHECK(door == 11);
  CHECK(marker == 22);
}

TEST_CASE("the navigation state predicates on hand-checked cells (goal 81)",
          "[domains][navigation]") {
  // Goal 81: room F (r6), row 7, third column of F; F's only door d8 (cell 124) opens down onto
  // corridor c (c3) at cell 134, which carries marker m17.
  const auto by_cell = atoms_by_cell(compile_goal(81).model);
  const std::map<int, std::string> expected{
      // inside F next to its door, Manhattan 2: door and corridor farther than the agent
      {114, "awayGoal(c3) awayGoal(d8) inRoom(r6) nearGoal seeAdjCorridor(c3) seeDoor(d8)"},
      // corridor c in front of F's door (cell 134, marker m17): room F (distance 0) and the door
      // are nearer; the markers m16 (132) and m18 (136) on either side are farther, since the way
      // to the goal turns up here
      {134,
       "appGoal(d8) appGoal(r6) awayGoal(m16) awayGoal(m18) inCorridor(c3) nearGoal seeAdjRoom(r6) "
       "seeDoor(d8) "
       "seeMarkerFar(m16) seeMarkerFar(m18) seeMarkerNext(m17)"},
      // one cell east: the door two steps away, m17 nearer, m18 farther; Manhattan 4 + 1 = 5
      {135,
       "appGoal(d8) appGoal(m17) awayGoal(m18) inCorridor(c3) nearGoal seeDoor(d8) "
       "seeMarkerNear(m17) "
       "seeMarkerNear(m18)"},
      // inside E, below its top door d5: for goal 81 the way out is the bottom door d7, so d5 and
      // corridor a are farther (E has two doors; a region's distance is that of its nearest cell)
      // (Manhattan 4 from the goal)
      {78, "awayGoal(c1) awayGoal(d5) inRoom(r5) nearGoal seeAdjCorridor(c1) seeDoor(d5)"},
      // room G, two steps from its east door d6 (105), Manhattan 8: the paper's sigma_2 again
      {88, "appGoal(d6) inRoom(r7) seeDoor(d6)"},
      // room A, only floor in view, Manhattan 6 + 8 from the goal
      {1, "inRoom(r1) seeEmptySpace"},
  };
  for (const auto& [cell, text] : expected) {
    INFO("cell " << cell);
    CHECK(description(by_cell.at(cell)) == text);
  }
}

TEST_CASE("the navigation actions: one step towards the object seen, slip as a task parameter",
          "[domains][navigation]") {
  const domain::CompiledTask task = compile_goal(4);
  using Moves = std::map<std::string, std::map<int, double>>;
  // On marker m3 (cell 57), next to E's door d5 (72) below: the door and room E are one step
  // down, m2 (55) two steps west, m4 (59) two steps east.
  CHECK(moves_of(task.model, 57) == Moves{{"goToDoorAwayGoal(d5)", {{72, 1.0}}},
                                          {"goToRoomAwayGoal(r5)", {{72, 1.0}}},
                                          {"goToMarkerAppGoal(m2)", {{56, 1.0}}},
                                          {"goToMarkerAwayGoal(m4)", {{58, 1.0}}}});
  // Cell 35, inside A next to its door d1 (49), goal 4 two rows up and one column right: out
  // through the door, or over the floor of A: 19 (up) and 36 (right) are nearer the goal, 34
  // (left) farther; the door cell is not floor.
  const Moves at35 = moves_of(task.model, 35);
  CHECK(at35.at("goToDoorAwayGoal(d1)") == std::map<int, double>{{49, 1.0}});
  CHECK(at35.at("goToCorridorAwayGoal(c1)") == std::map<int, double>{{49, 1.0}});
  CHECK(at35.at("goToEmptyAppGoal") == std::map<int, double>{{19, 0.5}, {36, 0.5}});
  CHECK(at35.at("goToEmptyAwayGoal") == std::map<int, double>{{34, 1.0}});
  CHECK(at35.size() == 4);
  // On E's door cell (72): the door itself cannot be gone to; the corridor cell 57 is one step up.
  CHECK(moves_of(task.model, 72).count("goToDoorAppGoal(d5)") == 0);
  CHECK(moves_of(task.model, 72).at("goToCorridorAppGoal(c1)") == std::map<int, double>{{57, 1.0}});
  // slip=p10: every move fails with probability 0.1 and the robot stays.
  const domain::CompiledTask noisy = compile_goal(4, "p10");
  CHECK(noisy.model.num_states() == 184);
  const Moves noisy57 = moves_of(noisy.model, 57);
  REQUIRE(noisy57.count("goToMarkerAppGoal(m2)") == 1);
  CHECK(noisy57.at("goToMarkerAppGoal(m2)").at(56) == Approx(0.9));
  CHECK(noisy57.at("goToMarkerAppGoal(m2)").at(57) == Approx(0.1));
  CHECK(abstraction::abstract_task(noisy).num_abstract_states() ==
        abstraction::abstract_task(task).num_abstract_states());
}

TEST_CASE("the navigation goal is reachable from every cell and V* is positive everywhere",
          "[domains][navigation]") {
  for (const int g : paper_goals) {
    const domain::CompiledTask task = compile_goal(g);
    const auto v = eval::value_iteration(task.model).values;
    for (rmdp::StateId s = 0; s < task.model.num_states(); ++s) {
      INFO("goal " << g << ", state " << task.model.state_name(s));
      if (!task.model.is_goal(s))
        CHECK(v[s] > 0.0);  // R = 1 only at the goal: V*(s) > 0 iff reachable
    }
  }
}

TEST_CASE("the five navigation tasks have 23..32 abstract states (variant semantics)",
          "[domains][navigation]") {
  for (const int g : paper_goals) {
    const domain::CompiledTask task = compile_goal(g);
    const abstraction::Abstraction abs = abstraction::abstract_task(task);
    std::cout << "navigation goal=" << g << ": |S_ab| = " << abs.num_abstract_states()
              << ", mean abstract actions per sigma = " << abs.mean_abstract_actions()
              << ", compile " << task.statistics.seconds << " s\n";
    INFO("goal " << g);
    CHECK(abs.num_abstract_states() >= 23);
    CHECK(abs.num_abstract_states() <= 32);
    // The restriction behind "8 abstract actions for each abstract state": in a room no marker
    // action, in a corridor no empty-space action, so each sigma draws on at most 8 of the 10.
    for (abstraction::AbstractStateId sigma = 0; sigma < abs.num_abstract_states(); ++sigma) {
      const std::string name = abs.state_name(sigma);
      const bool room = name.find("inRoom(") != std::string::npos;
      INFO(name);
      CHECK(room != (name.find("inCorridor(") != std::string::npos));
      for (const abstraction::AbstractActionId alpha : abs.abstract_actions(sigma)) {
        const std::string action = abs.action_name(alpha);
        CHECK(action.find(room ? "Marker" : "Empty") == std::string::npos);
      }
    }
  }
}

TEST_CASE("navigation goal 4: the paper's sigma_1 and sigma_2, and the partition verifies",
          "[domains][navigation]") {
  const domain::CompiledTask task = compile_goal(4);
  const abstraction::Abstraction abs = abstraction::abstract_task(task);
  const auto sigma1 = abs.find_state("inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal");
  const auto sigma2 = abs.find_state("inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
  REQUIRE(sigma1.has_value());
  REQUIRE(sigma2.has_value());
  CHECK(abs.members(*sigma1).size() >= 1);
  CHECK(abs.members(*sigma2).size() >= 10);
  const abstraction::PartitionReport report = abstraction::verify_partition(abs);
  INFO(abstraction::describe(report, abs));
  CHECK(report.is_partition());
}

TEST_CASE("a navigation map that disagrees with the declared constants is rejected with a message",
          "[domains][navigation]") {
  const fs::path root =
      fs::temp_directory_path() / ("rmdp-test-navigation-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "domains");
  fs::create_directories(root / "kb");
  fs::copy_file(source_dir / "kb" / "navigation.pl", root / "kb" / "navigation.pl");
  fs::copy_file(navigation_path, root / "domains" / "navigation.rmdp");
  std::string map = read_text(map_path);
  // Marker m13 at the west end of corridor c replaced by a plain corridor cell: 21 markers, 22
  // declared.
  const auto at = map.find("#3c3c");
  REQUIRE(at != std::string::npos);
  map.replace(at, 5, "#cc3c");
  std::ofstream(root / "domains" / "navigation.map", std::ios::binary) << map;
  std::string message;
  try {
    domain::compile(domain::load_domain((root / "domains" / "navigation.rmdp").string()),
                    {{"goal", "4"}});
  } catch (const std::exception& e) {
    message = e.what();
  }
  fs::remove_all(root);
  INFO(message);
  CHECK_THAT(message, Catch::Matchers::Contains("the map defines the markers"));
}

namespace {

domain::CompiledTask compile_reading(int goal, const std::string& distance,
                                     const std::string& ties = "neither",
                                     const std::string& step_cost = "h0") {
  return domain::compile(domain::load_domain(navigation_path.string()),
                         {{"goal", std::to_string(goal)},
                          {"distance", distance},
                          {"ties", ties},
                          {"step_cost", step_cost}});
}

/// The number of states from which some action sequence reaches a goal.
std::size_t states_reaching_goal(const model::TabularRmdp& model) {
  const auto v = eval::value_iteration(model).values;
  std::size_t n = 0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) n += model.is_goal(s) || v[s] > 0.0;
  return n;
}

}  // namespace

TEST_CASE("the navigation task parameters default to the path reading, no ties, no step cost",
          "[domains][navigation]") {
  for (const int g : {4, 181}) {
    const domain::CompiledTask implicit = compile_goal(g);
    const domain::CompiledTask explicit_defaults = compile_reading(g, "path", "neither", "h0");
    INFO("goal " << g);
    REQUIRE(implicit.model.num_states() == explicit_defaults.model.num_states());
    for (rmdp::StateId s = 0; s < implicit.model.num_states(); ++s)
      CHECK(implicit.model.state_name(s) == explicit_defaults.model.state_name(s));
    for (int cell = 1; cell <= 184; ++cell) {
      INFO("cell " << cell);
      CHECK(moves_of(implicit.model, cell).empty() == (cell == g));  // the goal is absorbing
      CHECK(moves_of(implicit.model, cell) == moves_of(explicit_defaults.model, cell));
    }
  }
}

TEST_CASE("the navigation distance and ties parameters: Manhattan and straight-line readings",
          "[domains][navigation]") {
  using Moves = std::map<std::string, std::map<int, double>>;
  // Goal 4 is column 4, row 1. On marker m3 (cell 57, column 5 of corridor a, row 5) the markers
  // m2 (55, column 3) and m4 (59, column 7) are two steps away. By shortest path m2 is nearer the
  // goal (through door d1); by Manhattan and straight-line distance m2 and the agent are exactly
  // as far (|dx| = 1 for both), m4 is farther.
  const Moves path = moves_of(compile_reading(4, "path").model, 57);
  CHECK(path.count("goToMarkerAppGoal(m2)") == 1);
  for (const std::string metric : {"manhattan", "euclidean"}) {
    INFO(metric);
    const Moves neither = moves_of(compile_reading(4, metric, "neither").model, 57);
    CHECK(neither.count("goToMarkerAppGoal(m2)") == 0);
    CHECK(neither.count("goToMarkerAwayGoal(m2)") == 0);
    CHECK(neither.at("goToMarkerAwayGoal(m4)") == std::map<int, double>{{58, 1.0}});
    const Moves away = moves_of(compile_reading(4, metric, "away").model, 57);
    CHECK(away.at("goToMarkerAwayGoal(m2)") == std::map<int, double>{{56, 1.0}});
    const Moves app = moves_of(compile_reading(4, metric, "app").model, 57);
    CHECK(app.at("goToMarkerAppGoal(m2)") == std::map<int, double>{{56, 1.0}});
  }
  // Cell 35 inside room A (column 3, row 3): by Manhattan distance both 19 (up) and 36 (right)
  // are one nearer the goal and 34 (left) one farther, as by path; straight-line distance agrees.
  const Moves manhattan35 = moves_of(compile_reading(4, "manhattan").model, 35);
  CHECK(manhattan35.at("goToEmptyAppGoal") == std::map<int, double>{{19, 0.5}, {36, 0.5}});
  CHECK(manhattan35.at("goToEmptyAwayGoal") == std::map<int, double>{{34, 1.0}});
  // Room B (cells 5-8, 20-23, 37-40) lies east of A: geometrically its floor nearest to the goal
  // is its west wall, so without ties the robot east of m3 can never pass it westwards, and only
  // the cells of A and around its door reach the goal. Counting ties as either side restores
  // every route.
  CHECK(states_reaching_goal(compile_reading(4, "path").model) == 184);
  CHECK(states_reaching_goal(compile_reading(4, "manhattan", "neither").model) < 184);
  for (const std::string metric : {"manhattan", "euclidean"})
    for (const std::string ties : {"away", "app"}) {
      INFO(metric << ", ties " << ties);
      for (const int g : paper_goals)
        CHECK(states_reaching_goal(compile_reading(g, metric, ties).model) == 184);
    }
}

TEST_CASE("the navigation step_cost parameter adds a cost to every step, the goal's included",
          "[domains][navigation]") {
  const std::pair<const char*, double> costs[] = {
      {"h0", 0.0}, {"h1", 0.01}, {"h2", 0.02}, {"h5", 0.05}};
  for (const auto& [name, cost] : costs) {
    INFO(name);
    const domain::CompiledTask task = compile_reading(4, "path", "neither", name);
    for (rmdp::StateId s = 0; s < task.model.num_states(); ++s)
      CHECK(task.model.state_reward(s) == Approx((task.model.is_goal(s) ? 1.0 : 0.0) - cost));
  }
}
