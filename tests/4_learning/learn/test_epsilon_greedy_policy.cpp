#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "policy_sampling.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"

using namespace rmdp::learn;
using rmdp::ActionId;
using rmdp::test::check_sampling_matches_distribution;
using rmdp::test::sample_q;

TEST_CASE("epsilon-greedy mixes the uniform and the greedy distributions", "[policy]") {
  const QFunction q = sample_q();
  const EpsilonGreedyPolicy policy(q, 0.2);
  const std::vector<ActionId> allowed{0, 1, 2, 3};
  std::vector<double> d(4);
  policy.distribution(0, allowed, d);
  CHECK(d[0] == Approx(0.05));
  CHECK(d[1] == Approx(0.45));
  check_sampling_matches_distribution(policy, allowed, 12);
  CHECK_THROWS_AS(EpsilonGreedyPolicy(q, 1.5), std::invalid_argument);
}
