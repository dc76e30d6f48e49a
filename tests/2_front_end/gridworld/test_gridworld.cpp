#include <catch2/catch.hpp>

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"

using namespace rmdp;
using namespace rmdp::model;
using Catch::Matchers::Contains;

TEST_CASE("the shipped gridworld has 184 cells and 10 moves", "[gridworld]") {
  const TabularRmdp m = rmdp::gridworld::make_default_gridworld();
  CHECK(m.num_states() == 184);
  CHECK(m.num_actions() == 10);
  std::size_t goals = 0, pairs = 0;
  double b0 = 0.0;
  for (StateId s = 0; s < m.num_states(); ++s) {
    goals += m.is_goal(s);
    b0 += m.initial_distribution()[s];
    if (!m.is_goal(s)) CHECK(m.initial_distribution()[s] == Approx(1.0 / 183));
    for (ActionId a : m.allowed_actions(s)) CHECK(m.outcomes(m.pair_index(s, a)).size() == 1);
    pairs += m.allowed_actions(s).size();
  }
  CHECK(pairs == m.num_pairs());
  CHECK(pairs >= 183);  // so the loop checked moves: at least one per non-goal cell
  CHECK(goals == 1);
  CHECK(b0 == Approx(1.0));
  CHECK(m.state_name(0) == "at(c1)");
  CHECK(m.action_name(9) == "move(jumpSouth)");
}

TEST_CASE("malformed gridworld maps are rejected with their position", "[gridworld]") {
  rmdp::gridworld::GridworldSpec spec;
  spec.moves = rmdp::gridworld::compass_moves();
  spec.map = "..\n.x\n";
  CHECK_THROWS_WITH(rmdp::gridworld::make_gridworld(spec),
                    Contains("row 2, column 2: unexpected 'x'"));
  spec.map = "..\n...G\n";
  CHECK_THROWS_WITH(rmdp::gridworld::make_gridworld(spec),
                    Contains("row 2 has 4 characters, expected 2"));
  spec.map = "..\n..\n";
  CHECK_THROWS_WITH(rmdp::gridworld::make_gridworld(spec), Contains("no goal"));
}
