#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "policy_sampling.hpp"
#include "rmdp/4_learning/learn/softmax_policy.hpp"

using namespace rmdp::learn;
using rmdp::ActionId;
using rmdp::test::check_sampling_matches_distribution;
using rmdp::test::sample_q;

TEST_CASE("softmax follows exp(Q / temperature)", "[policy]") {
  const QFunction q = sample_q();
  const SoftmaxPolicy policy(q, 2.0);
  const std::vector<ActionId> allowed{0, 1, 3};
  std::vector<double> d(3);
  policy.distribution(0, allowed, d);
  const double z = std::exp(0.5) + std::exp(1.5) + std::exp(-1.0);
  CHECK(d[0] == Approx(std::exp(0.5) / z));
  CHECK(d[1] == Approx(std::exp(1.5) / z));
  check_sampling_matches_distribution(policy, allowed, 13);
  CHECK_THROWS_AS(SoftmaxPolicy(q, 0.0), std::invalid_argument);
}
