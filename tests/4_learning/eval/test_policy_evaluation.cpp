#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"
#include "rmdp/4_learning/learn/uniform_policy.hpp"
#include "support/small_models.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using test::max_difference;

TEST_CASE("V^pi of a stochastic chain has its closed form", "[evaluation]") {
  const double p = 0.7, gamma = 0.9;
  const std::size_t n = 6;
  const model::TabularRmdp chain = test::make_chain(n, p, gamma);
  const std::vector<rmdp::ActionId> right(n, 0);
  const eval::PairDistribution pi = eval::deterministic_distribution(chain, right);
  const std::vector<double> v = eval::evaluate_policy(chain, pi);
  const double x = p / (1.0 - gamma * (1.0 - p));
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double expected = std::pow(x, static_cast<double>(n - 1 - i)) *
                            std::pow(gamma, static_cast<double>(n - 2 - i));
    CHECK(v[i] == Approx(expected).epsilon(1e-12));
  }
  CHECK(v[n - 1] == 0.0);  // the goal: the episode has ended, R(goal) was paid on entry
  CHECK(eval::initial_value(chain, v) == Approx(v[0]).epsilon(1e-15));
  CHECK(eval::bellman_residual(chain, pi, v) < 1e-12);
}

TEST_CASE("a policy that never moves has value zero", "[evaluation]") {
  const model::TabularRmdp chain = test::make_chain(4, 1.0, 0.9);
  const eval::PairDistribution pi =
      eval::deterministic_distribution(chain, std::vector<rmdp::ActionId>(4, 1));
  CHECK(max_difference(eval::evaluate_policy(chain, pi), std::vector<double>(chain.num_states())) ==
        0.0);
}

TEST_CASE("the sparse solve equals iterative evaluation to 1e-9", "[evaluation]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.3);
  const eval::PairDistribution uniform = eval::pair_distribution(model, learn::UniformPolicy{});
  const std::vector<double> direct = eval::evaluate_policy(model, uniform);
  const std::vector<double> iterative = eval::evaluate_policy_iteratively(model, uniform, 1e-14);
  CHECK(max_difference(direct, iterative) < 1e-9);
  CHECK(eval::bellman_residual(model, uniform, direct) < 1e-12);
  CHECK(*std::max_element(direct.begin(), direct.end()) > 0.0);
  CHECK(*std::max_element(direct.begin(), direct.end()) <= 1.0);
}

TEST_CASE("a non-distribution is rejected", "[evaluation]") {
  const model::TabularRmdp chain = test::make_chain(3, 1.0, 0.9);
  eval::PairDistribution pi(chain.num_pairs(), 0.0);
  CHECK_THROWS_AS(eval::evaluate_policy(chain, pi), Error);
  CHECK_THROWS_AS(eval::deterministic_distribution(chain, std::vector<rmdp::ActionId>{0, 0}),
                  Error);
}
