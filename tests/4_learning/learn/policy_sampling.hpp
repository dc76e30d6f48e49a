#pragma once
// Shared by the tests of the learn policies: a sampled policy against its own distribution, a
// small Q row with a tie and a best action outside A^s, and the greedy draw protocol as a scan.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::test {

// Empirical distribution of policy.sample over `allowed`, compared with policy.distribution.
template <class P>
inline void check_sampling_matches_distribution(const P& policy,
                                                const std::vector<ActionId>& allowed,
                                                std::uint64_t seed) {
  INFO("seed " << seed);
  rmdp::Rng rng(seed);
  std::vector<double> expected(allowed.size());
  policy.distribution(0, allowed, expected);
  double total = 0.0;
  for (double p : expected) total += p;
  CHECK(total == Approx(1.0).epsilon(1e-12));
  std::vector<int> count(allowed.size(), 0);
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) {
    const ActionId a = policy.sample(0, allowed, rng);
    const auto k = std::find(allowed.begin(), allowed.end(), a) - allowed.begin();
    REQUIRE(static_cast<std::size_t>(k) < allowed.size());
    ++count[static_cast<std::size_t>(k)];
  }
  for (std::size_t k = 0; k < allowed.size(); ++k)
    CHECK(static_cast<double>(count[k]) / draws == Approx(expected[k]).margin(0.012));
}

inline learn::QFunction sample_q() {
  learn::QFunction q(1, 5);
  q(0, 0) = 1.0;
  q(0, 1) = 3.0;
  q(0, 2) = 3.0;  // tie with action 1
  q(0, 3) = -2.0;
  q(0, 4) = 10.0;  // best, but not allowed below
  return q;
}

// The greedy draw protocol written as a plain compare-and-branch scan: the maximum (a value is
// taken when it is greater than the best so far, so NaN after a[0] is skipped), then one
// uniform_index over the tied actions when there are several; a[0] when nothing ties (NaN).
inline ActionId scan_argmax(const double* values, const std::vector<ActionId>& allowed,
                            rmdp::Rng& rng) {
  double best = values[allowed[0]];
  for (const ActionId a : allowed)
    if (values[a] > best) best = values[a];
  std::vector<ActionId> tied;
  for (const ActionId a : allowed)
    if (values[a] == best) tied.push_back(a);
  if (tied.empty()) return allowed[0];
  if (tied.size() == 1) return tied[0];
  return tied[rmdp::uniform_index(rng, tied.size())];
}

}  // namespace rmdp::test
