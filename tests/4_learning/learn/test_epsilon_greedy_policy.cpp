#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "policy_sampling.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"

using namespace rmdp::learn;
using rmdp::ActionId;
using rmdp::test::check_sampling_matches_distribution;
using rmdp::test::sample_q;
using rmdp::test::scan_argmax;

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

TEST_CASE("epsilon-greedy returns the plain protocol's action and makes its draws", "[policy]") {
  // The protocol: one uniform_real coin; below epsilon one uniform_index over A^s, else the
  // greedy scan's choice and draws. Rows over a few values (ties are frequent), with -0.0 next to
  // 0.0 and the odd NaN (also at a[0]); A^s of 1 to 8 actions (the path without branches on the
  // coin or the size takes up to 4) as random subsets; epsilon 0, 1 and between.
  rmdp::Rng data(20261218);
  const double levels[] = {-1.0, -0.0, 0.0, 0.5, 0.5, 1.0, std::nan("")};
  const double epsilons[] = {0.0, 0.2, 0.5, 1.0};
  std::size_t explored = 0, ties_broken = 0, small = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const std::size_t num_actions = 1 + rmdp::uniform_index(data, 8);
    QFunction q(1, num_actions);
    const bool with_nan = rmdp::uniform_index(data, 4) == 0;
    for (std::size_t a = 0; a < num_actions; ++a)
      q(0, static_cast<ActionId>(a)) = levels[rmdp::uniform_index(data, with_nan ? 7 : 6)];
    std::vector<ActionId> allowed;
    for (std::size_t a = 0; a < num_actions; ++a)
      if (rmdp::uniform_index(data, 4) != 0) allowed.push_back(static_cast<ActionId>(a));
    if (allowed.empty()) allowed.push_back(static_cast<ActionId>(num_actions - 1));
    const double epsilon = epsilons[rmdp::uniform_index(data, 4)];
    const EpsilonGreedyPolicy policy(q, epsilon);
    const std::uint64_t draw_seed = data();
    rmdp::Rng library_rng(draw_seed), plain_rng(draw_seed);
    const ActionId got = policy.sample(0, allowed, library_rng);
    const bool explore = rmdp::uniform_real(plain_rng) < epsilon;
    const ActionId expected = explore ? allowed[rmdp::uniform_index(plain_rng, allowed.size())]
                                      : scan_argmax(q.row(0), allowed, plain_rng);
    INFO("trial " << trial << ", |A^s| = " << allowed.size() << ", epsilon " << epsilon);
    REQUIRE(got == expected);
    REQUIRE(library_rng == plain_rng);
    rmdp::Rng coin_only(draw_seed);
    coin_only();
    explored += explore;
    ties_broken += !explore && library_rng != coin_only;
    small += allowed.size() <= 4;
  }
  CHECK(explored > 10000);
  CHECK(ties_broken > 3000);
  CHECK(small > 15000);
}
