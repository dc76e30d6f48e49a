// Terminal states that are not goals end the episode like goals: V = 0 after entry, in value
// iteration and in policy evaluation, and the same values as disguising them as goals.

#include <catch2/catch.hpp>

#include <vector>

#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "support/small_models.hpp"
#include "support/test_support.hpp"

using namespace rmdp;

TEST_CASE("V* of the cliff walk stops at the terminal state", "[value-iteration][terminal]") {
  const model::TabularRmdp cliff = test::make_cliff(0.9, 0.9);
  REQUIRE(cliff.is_terminal(3));
  REQUIRE_FALSE(cliff.is_goal(3));
  const eval::ValueIterationResult vi = eval::value_iteration(cliff, 1e-13);
  const double v1 = 2 * 0.9 - 1;
  CHECK(vi.values[1] == Approx(v1).epsilon(1e-12));
  CHECK(vi.values[0] == Approx(0.9 * 0.9 * v1 - 0.1).epsilon(1e-12));
  CHECK(vi.values[2] == 0.0);
  CHECK(vi.values[3] == 0.0);
  CHECK(vi.policy[0] == 0);
  CHECK(vi.policy[1] == 0);
  CHECK(eval::bellman_optimality_residual(cliff, vi.values) < 1e-12);
}

TEST_CASE("a terminal state has the values of the same state disguised as a zero-action goal",
          "[value-iteration][policy-evaluation][terminal]") {
  for (const double p : {0.9, 0.5, 0.1}) {
    INFO("p = " << p);
    const model::TabularRmdp terminal = test::make_cliff(p, 0.95);
    const model::TabularRmdp disguised = test::make_cliff(p, 0.95, true);
    REQUIRE(disguised.is_goal(3));
    const eval::ValueIterationResult a = eval::value_iteration(terminal, 1e-13);
    const eval::ValueIterationResult b = eval::value_iteration(disguised, 1e-13);
    CHECK(test::max_difference(a.values, b.values) < 1e-12);
    CHECK(a.policy == b.policy);
    // V^pi of "always stay" and of "always right" too.
    for (const ActionId action : {ActionId{0}, ActionId{1}}) {
      const std::vector<ActionId> pi(4, action);
      const std::vector<double> va =
          eval::evaluate_policy(terminal, eval::deterministic_distribution(terminal, pi));
      const std::vector<double> vb =
          eval::evaluate_policy(disguised, eval::deterministic_distribution(disguised, pi));
      CHECK(test::max_difference(va, vb) < 1e-12);
      CHECK(va[3] == 0.0);
    }
  }
}

TEST_CASE("V^pi of always right on the cliff walk is hand-computed",
          "[policy-evaluation][terminal]") {
  const model::TabularRmdp cliff = test::make_cliff(0.5, 0.9);
  const std::vector<ActionId> right(4, 0);
  const std::vector<double> v =
      eval::evaluate_policy(cliff, eval::deterministic_distribution(cliff, right));
  // V(s1) = 0.5 * 1 + 0.5 * (-1) = 0; V(s0) = 0.5 * (0 + 0.9 * 0) + 0.5 * (-1) = -0.5.
  CHECK(v[1] == Approx(0.0).margin(1e-12));
  CHECK(v[0] == Approx(-0.5).epsilon(1e-12));
}
