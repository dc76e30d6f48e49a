// rmdp::navigation's policies as arrows: the grounding of abstract policies, and arrows of the
// optimal policy (they lead to the goal).

#include <catch2/catch.hpp>

#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "navigation_fixture.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"

using namespace rmdp;
using namespace rmdp::test;
using navigation::Direction;
namespace fs = std::filesystem;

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
