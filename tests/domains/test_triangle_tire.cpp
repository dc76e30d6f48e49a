// Triangle tire world (domains/ppddl/triangle_tire): a hand-written model of its dynamics, built
// from the competitions' description, against the PPDDL files compiled through rmdp.
//
// The known structure: the triangle has m = 2n+1 rows, row i holding the locations l-i-1 ...
// l-i-(m+1-i). The car starts at l-1-1 and must reach l-1-m, the other end of the base. The road
// along the base is the shortest (m-1 moves) and has no spare tire. The road up the left edge
// (l-1-1, l-2-1, ..., l-m-1) and down the right edge (l-(m-1)-2, ..., l-1-m) has a spare at every
// location between the two corners, so a car that follows it and changes each flat tire where it
// happens reaches the goal with probability 1: MAXPROB = 1, although the shortest route succeeds
// only when none of its first m-2 moves gives a flat tire (probability 2^-(m-2)).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "reference_compare.hpp"
#include "reference_mdp.hpp"

using namespace rmdp::test;
namespace fs = std::filesystem;

namespace {

/// The triangle of size n, by the rule of the competition's problem generator: odd rows have
/// roads along them; between row i and row i+1, location j of row i+1 has a road from l-i-j and
/// one to l-i-(j+1), for every j when i is odd and for odd j when i is even; spares lie at every
/// location of the even rows and at the odd-numbered locations of the odd rows above the base.
struct Triangle {
  int m = 0;
  std::vector<std::pair<int, int>> cells;  // (row, column), index = location id
  std::vector<std::vector<int>> roads;     // roads[from] = locations `to`
  std::vector<bool> spare;

  explicit Triangle(int n) : m(2 * n + 1) {
    for (int i = 1; i <= m; ++i)
      for (int j = 1; j <= length(i); ++j) cells.emplace_back(i, j);
    roads.resize(cells.size());
    spare.resize(cells.size());
    for (int i = 1; i <= m; ++i) {
      for (int j = 1; j <= length(i); ++j) {
        if (i % 2 == 1 && j < length(i)) road(i, j, i, j + 1);
        spare[id(i, j)] = i >= 2 && (i % 2 == 0 || j % 2 == 1);
      }
      if (i == m) continue;
      for (int j = 1; j <= length(i + 1); ++j)
        if (i % 2 == 1 || j % 2 == 1) {
          road(i, j, i + 1, j);
          road(i + 1, j, i, j + 1);
        }
    }
  }
  int length(int row) const { return m + 1 - row; }
  int id(int row, int column) const {
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (cells[k] == std::pair{row, column}) return static_cast<int>(k);
    throw std::logic_error("no such location");
  }
  std::string name(int location) const {
    return "l_" + std::to_string(cells[location].first) + "_" +
           std::to_string(cells[location].second);
  }
  int start() const { return id(1, 1); }
  int goal() const { return id(1, m); }

 private:
  void road(int i1, int j1, int i2, int j2) { roads[id(i1, j1)].push_back(id(i2, j2)); }
};

struct Car {
  int at = 0;
  bool flat = false;
  bool has_spare = false;
  std::vector<bool> spare_in;
};

/// The domain's three actions, from its description: move-car along a road when the tire is not
/// flat (a flat tire with probability 1/2), loadtire where a spare lies (the car then has one,
/// however many it had), changetire whenever the car has a spare (flat or not).
struct TriangleDynamics {
  const Triangle& t;

  std::string key(const Car& c) const {
    std::vector<std::string> atoms{"vehicle_at(" + t.name(c.at) + ")"};
    if (!c.flat) atoms.push_back("not_flattire");
    if (c.has_spare) atoms.push_back("hasspare");
    for (std::size_t l = 0; l < c.spare_in.size(); ++l)
      if (c.spare_in[l]) atoms.push_back("spare_in(" + t.name(static_cast<int>(l)) + ")");
    return make_state_key(atoms);
  }
  bool goal(const Car& c) const { return c.at == t.goal(); }
  double entry_reward(const Car& c) const { return goal(c) ? 100.0 : 0.0; }

  std::vector<std::pair<std::string, std::vector<Branch<Car>>>> actions(const Car& c) const {
    std::vector<std::pair<std::string, std::vector<Branch<Car>>>> out;
    if (!c.flat)
      for (const int to : t.roads[c.at]) {
        Car intact = c, punctured = c;
        intact.at = punctured.at = to;
        punctured.flat = true;
        out.push_back(
            {"move_car(" + t.name(c.at) + "," + t.name(to) + ")",
             {{intact, 0.5, entry_reward(intact)}, {punctured, 0.5, entry_reward(punctured)}}});
      }
    if (c.spare_in[c.at]) {
      Car loaded = c;
      loaded.has_spare = true;
      loaded.spare_in[c.at] = false;
      out.push_back({"loadtire(" + t.name(c.at) + ")", {{loaded, 1.0, 0.0}}});
    }
    if (c.has_spare) {
      Car changed = c;
      changed.has_spare = false;
      changed.flat = false;
      out.push_back({"changetire", {{changed, 1.0, 0.0}}});
    }
    return out;
  }
};

ReferenceMdp triangle_reference(const Triangle& t) {
  Car start;
  start.at = t.start();
  start.spare_in = t.spare;
  return explore(TriangleDynamics{t}, start, 0.95);
}

/// The safe policy: along the left edge then the right edge; load the spare wherever one lies and
/// the car has none, change a flat tire at once.
std::string safe_policy(const Triangle& t, const std::string& key) {
  for (std::size_t l = 0; l < t.cells.size(); ++l) {
    const int loc = static_cast<int>(l);
    if (key.find("vehicle_at(" + t.name(loc) + ")") == std::string::npos) continue;
    const bool flat = key.find("not_flattire") == std::string::npos;
    const bool spare = key.find("hasspare") != std::string::npos;
    const bool spare_here = key.find("spare_in(" + t.name(loc) + ")") != std::string::npos;
    if (!spare && spare_here) return "loadtire(" + t.name(loc) + ")";
    if (flat) return spare ? "changetire" : "";
    const auto [row, column] = t.cells[l];
    if (column == 1 && row < t.m)
      return "move_car(" + t.name(loc) + "," + t.name(t.id(row + 1, 1)) + ")";
    if (column == t.length(row) && row > 1)
      return "move_car(" + t.name(loc) + "," + t.name(t.id(row - 1, column + 1)) + ")";
    return "";  // off the edge
  }
  return "";
}

/// The shortest policy: straight along the base; a flat tire ends it unless a spare is to hand.
std::string base_policy(const Triangle& t, const std::string& key) {
  for (int j = 1; j < t.m; ++j)
    if (key.find("vehicle_at(" + t.name(t.id(1, j)) + ")") != std::string::npos)
      return key.find("not_flattire") == std::string::npos
                 ? std::string{}
                 : "move_car(" + t.name(t.id(1, j)) + "," + t.name(t.id(1, j + 1)) + ")";
  return "";
}

const fs::path triangle_dir = fs::path{RMDP_SOURCE_DIR} / "domains" / "ppddl" / "triangle_tire";

}  // namespace

TEST_CASE("triangle tire world reference: the safe route along the edge reaches the goal surely") {
  const int largest = compared_in_this_build(65324) ? 3 : 2;  // size 3: p03's 65,324 states
  for (int n = 1; n <= largest; ++n) {
    INFO("size " << n);
    const Triangle t(n);
    const ReferenceMdp m = triangle_reference(t);
    const auto policy_safe = [&](const std::string& key) { return safe_policy(t, key); };
    const auto policy_base = [&](const std::string& key) { return base_policy(t, key); };
    CHECK(reference_maxprob(m)[m.initial] == Approx(1.0).margin(1e-12));
    CHECK(reference_policy_success(m, policy_safe) == Approx(1.0).margin(1e-12));
    CHECK(reference_policy_success(m, policy_base) == Approx(std::pow(0.5, t.m - 2)).margin(1e-12));
    CHECK(m.dead_ends() > 0);  // a flat tire where no spare lies, with none to hand
  }
}

TEST_CASE("triangle tire world: the compiled PPDDL problems equal the reference model") {
  // The figures of docs/ppddl.md's table: states, goal states, dead ends, V*(b0), MAXPROB.
  const auto [n, file, states, goals, dead_ends, v_star, maxprob] = GENERATE(
      table<int, const char*, std::size_t, std::size_t, std::size_t, const char*, const char*>(
          {{1, "p01.pddl", 80, 30, 2, "76.8058", "1"},
           {2, "p02.pddl", 2038, 702, 34, "58.0165", "1"},
           {3, "p03.pddl", 65324, 22654, 770, "45.9919", "1"}}));
  INFO(file);
  if (!compared_in_this_build(states)) {
    SUCCEED("compared in the unsanitized build only");
    return;
  }
  const Triangle t(n);
  const ReferenceMdp reference = triangle_reference(t);
  CHECK(reference.keys.size() == states);
  CHECK(reference.goal_states() == goals);
  CHECK(reference.dead_ends() == dead_ends);
  CHECK(six_digits(reference_values(reference)[reference.initial]) == v_star);
  CHECK(six_digits(reference_maxprob(reference)[reference.initial]) == maxprob);
  check_against_reference(compile_ppddl(triangle_dir / "domain.pddl", triangle_dir / file),
                          reference);
}
