#include <catch2/catch.hpp>
#include <vector>

#include "policy_sampling.hpp"
#include "rmdp/4_learning/learn/uniform_policy.hpp"

using namespace rmdp::learn;
using rmdp::ActionId;
using rmdp::test::check_sampling_matches_distribution;
using rmdp::test::sample_q;

TEST_CASE("uniform is uniform over A^s", "[policy]") {
  check_sampling_matches_distribution(UniformPolicy{}, {2, 5, 7}, 14);
}
