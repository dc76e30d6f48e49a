#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <vector>

#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "support/small_models.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using test::max_difference;

TEST_CASE("V* of the chain is the value of always moving right", "[value-iteration]") {
  const model::TabularRmdp chain = test::make_chain(5, 0.6, 0.95);
  const eval::ValueIterationResult vi = eval::value_iteration(chain, 1e-13);
  const double x = 0.6 / (1.0 - 0.95 * 0.4);
  CHECK(vi.values[0] == Approx(std::pow(x, 4) * std::pow(0.95, 3)).epsilon(1e-11));
  for (rmdp::StateId s = 0; s < 4; ++s) CHECK(vi.policy[s] == 0);
  CHECK(vi.error_bound <= 1e-13);
}

TEST_CASE("V* satisfies the Bellman optimality equation to 1e-9", "[value-iteration]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.2);
  const eval::ValueIterationResult vi = eval::value_iteration(model);
  CHECK(eval::bellman_optimality_residual(model, vi.values) < 1e-9);
  CHECK(vi.error_bound <= 1e-12);
  CHECK(vi.error_bound == Approx(0.95 / 0.05 * vi.residual));
  // The greedy policy of V* has value V* (policy evaluation agrees with value iteration).
  const std::vector<double> v =
      eval::evaluate_policy(model, eval::deterministic_distribution(model, vi.policy));
  CHECK(max_difference(v, vi.values) < 1e-9);
  // Q*(s, pi*(s)) = V*(s).
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    CHECK(vi.pair_values[model.pair_index(s, vi.policy[s])] == Approx(vi.values[s]).epsilon(1e-12));
  }
}

TEST_CASE("deterministic gridworld: V*(s) = gamma^(d(s) - 1) for d(s) moves to the goal",
          "[value-iteration]") {
  rmdp::gridworld::GridworldSpec spec;
  spec.map = "...\n.#G\n";
  spec.moves = rmdp::gridworld::compass_moves();
  const model::TabularRmdp m = rmdp::gridworld::make_gridworld(spec);
  const eval::ValueIterationResult vi = eval::value_iteration(m);
  // Cells: c1 c2 c3 / c4 # G(c5); distances to G: c3 = 1, c2 = 2, c1 = 3, c4 = 4.
  CHECK(vi.values[2] == Approx(1.0));
  CHECK(vi.values[1] == Approx(0.95));
  CHECK(vi.values[0] == Approx(0.95 * 0.95));
  CHECK(vi.values[3] == Approx(0.95 * 0.95 * 0.95));
}

TEST_CASE("the Bellman residual takes V = 0 in a goal, whatever the vector holds there",
          "[value-iteration]") {
  // s0 -> s1 (goal, R = 1 on entry): (B V)(s0) = max(1 + 0, 0 + gamma V(s0)), and a goal's own
  // backup is 0.
  const model::TabularRmdp chain = test::make_chain(2, 1.0, 0.9);
  std::vector<double> v{0.0, 0.5};
  // |(B V)(s0) - V(s0)| = |1 - 0| and |0 - V(s1)| = 0.5: a backup that bootstrapped on V(s1) would
  // give 1 + 0.9 * 0.5 in s0.
  CHECK(eval::bellman_optimality_residual(chain, v) == Approx(1.0));
  v = {1.0, 0.0};
  CHECK(eval::bellman_optimality_residual(chain, v) == 0.0);
  CHECK(eval::value_iteration(chain).values[0] == Approx(1.0));
}
