#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "policy_sampling.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"

using namespace rmdp::learn;
using rmdp::ActionId;
using rmdp::test::check_sampling_matches_distribution;
using rmdp::test::sample_q;
using rmdp::test::scan_argmax;

TEST_CASE("greedy picks the best allowed action and breaks ties uniformly", "[policy]") {
  const QFunction q = sample_q();
  const GreedyPolicy greedy(q);
  const std::vector<ActionId> allowed{0, 1, 2, 3};
  std::vector<double> d(4);
  greedy.distribution(0, allowed, d);
  CHECK(d == std::vector<double>{0.0, 0.5, 0.5, 0.0});
  check_sampling_matches_distribution(greedy, allowed, 11);
  rmdp::Rng rng(1);
  CHECK(greedy.sample(0, std::vector<ActionId>{0, 3, 4}, rng) == 4);
}

TEST_CASE("sample_argmax returns the scan's action and makes the scan's draws", "[policy]") {
  // Random rows over a few values (ties are frequent), or of distinct values (a unique maximum),
  // with -0.0 next to 0.0 and the odd NaN, also at a[0]; A^s of every size 1..200 (the vector
  // path changes at 64 actions), as random subsets, as every action, and as a run of consecutive
  // actions (the unaligned-load path above 64).
  const std::uint64_t seed = 20261213;
  INFO("seed " << seed);
  rmdp::Rng data(seed);
  const double levels[] = {-1.0, -0.0, 0.0, 0.25, 0.5, 0.5, 1.0, std::nan("")};
  std::size_t ties_seen = 0, nan_first_seen = 0, wide_seen = 0, wide_unique_seen = 0;
  std::size_t small_seen = 0, small_ties_seen = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    // One trial in four over at most 6 actions, where A^s has the four-action path's sizes.
    const std::size_t num_actions =
        1 + rmdp::uniform_index(data, rmdp::uniform_index(data, 4) == 0 ? 6 : 200);
    QFunction q(1, num_actions);
    const bool with_nan = rmdp::uniform_index(data, 4) == 0;
    const bool distinct = rmdp::uniform_index(data, 3) == 0;
    for (std::size_t a = 0; a < num_actions; ++a)
      q(0, static_cast<ActionId>(a)) =
          distinct ? rmdp::uniform_real(data) : levels[rmdp::uniform_index(data, with_nan ? 8 : 7)];
    if (distinct && with_nan)
      q(0, static_cast<ActionId>(rmdp::uniform_index(data, num_actions))) = std::nan("");
    std::vector<ActionId> allowed;
    const std::size_t shape = rmdp::uniform_index(data, 3);
    if (shape == 0) {  // a random subset
      for (std::size_t a = 0; a < num_actions; ++a)
        if (rmdp::uniform_index(data, 3) != 0) allowed.push_back(static_cast<ActionId>(a));
    } else {  // every action, or a run of consecutive ones
      const std::size_t from = shape == 1 ? 0 : rmdp::uniform_index(data, num_actions);
      const std::size_t to =
          shape == 1 ? num_actions : from + 1 + rmdp::uniform_index(data, num_actions - from);
      for (std::size_t a = from; a < to; ++a) allowed.push_back(static_cast<ActionId>(a));
    }
    if (allowed.empty()) allowed.push_back(static_cast<ActionId>(num_actions - 1));
    const std::uint64_t draw_seed = data();
    rmdp::Rng library_rng(draw_seed), scan_rng(draw_seed);
    const ActionId got = sample_argmax(q.row(0), allowed, library_rng);
    const ActionId expected = scan_argmax(q.row(0), allowed, scan_rng);
    INFO("trial " << trial << ", |A^s| = " << allowed.size());
    REQUIRE(got == expected);
    REQUIRE(library_rng == scan_rng);
    const bool tie_broken = library_rng != rmdp::Rng(draw_seed);
    ties_seen += tie_broken;
    nan_first_seen += std::isnan(q(0, allowed[0]));
    wide_seen += allowed.size() > 64;
    wide_unique_seen += allowed.size() > 64 && !tie_broken;
    small_seen += allowed.size() <= 4;
    small_ties_seen += allowed.size() <= 4 && tie_broken;
  }
  CHECK(small_seen > 3000);
  CHECK(small_ties_seen > 500);
  CHECK(ties_seen > 1000);
  CHECK(nan_first_seen > 100);
  CHECK(wide_seen > 5000);
  CHECK(wide_unique_seen > 1000);
}

TEST_CASE("select_bit finds the k-th set bit", "[policy]") {
  // Against clearing the lowest set bit k times, on every k of random words of every density, of
  // single bits, and of the full and top-heavy words.
  rmdp::Rng data(20261218);
  std::vector<std::uint64_t> words{~std::uint64_t{0}, std::uint64_t{1} << 63, 0xFF00000000000000ULL,
                                   0x8000000000000001ULL};
  for (unsigned bit = 0; bit < 64; ++bit) words.push_back(std::uint64_t{1} << bit);
  for (int i = 0; i < 3000; ++i) {
    std::uint64_t x = data();
    for (std::size_t thin = rmdp::uniform_index(data, 4); thin > 0; --thin) x &= data();
    if (rmdp::uniform_index(data, 2) == 0) x |= data();
    if (x != 0) words.push_back(x);
  }
  std::size_t checked = 0;
  for (const std::uint64_t x : words) {
    std::uint64_t rest = x;
    for (std::size_t k = 0; rest != 0; ++k, rest &= rest - 1) {
      INFO("x = " << x << ", k = " << k);
      REQUIRE(detail::select_bit(x, k) == static_cast<unsigned>(std::countr_zero(rest)));
      ++checked;
    }
  }
  CHECK(checked > 60000);
}

TEST_CASE("select_bit_few finds the k-th set bit of a mask of four bits", "[policy]") {
  std::size_t checked = 0;
  for (std::uint64_t x = 1; x < 16; ++x)
    for (std::size_t k = 0; k < static_cast<std::size_t>(std::popcount(x)); ++k) {
      INFO("x = " << x << ", k = " << k);
      REQUIRE(detail::select_bit_few(x, k) == detail::select_bit(x, k));
      ++checked;
    }
  CHECK(checked == 32);
}
