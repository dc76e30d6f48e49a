#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "rmdp/0_base/base/random.hpp"

TEST_CASE("uniform_index is in range and close to uniform", "[random]") {
  const std::uint64_t seed = 12345;
  INFO("seed " << seed);
  rmdp::Rng rng(seed);
  std::vector<int> count(7, 0);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const std::size_t k = rmdp::uniform_index(rng, 7);
    REQUIRE(k < 7);
    ++count[k];
  }
  for (int c : count) CHECK(std::abs(c - draws / 7) < 400);  // ~4.4 standard deviations
  CHECK(rmdp::uniform_index(rng, 1) == 0);
}

TEST_CASE("uniform_real lies in the half-open unit interval with mean one half", "[random]") {
  rmdp::Rng rng(7);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rmdp::uniform_real(rng);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
  }
  CHECK(sum / 100000 == Approx(0.5).margin(0.005));
}

TEST_CASE("the generator and draws are reproducible from the seed", "[random]") {
  rmdp::Rng a(42), b(42);
  for (int i = 0; i < 100; ++i)
    REQUIRE(rmdp::uniform_index(a, 1000) == rmdp::uniform_index(b, 1000));
  // std::mt19937_64's 10000th output is fixed by the standard.
  rmdp::Rng standard;
  standard.discard(9999);
  CHECK(standard() == 9981545732273789042ULL);
  CHECK(rmdp::derive_seed(1, 0) != rmdp::derive_seed(1, 1));
}

TEST_CASE("Rng draws exactly what std::mt19937_64 draws, after seed() and discard() too",
          "[random]") {
  for (const std::uint64_t seed : {0ULL, 1ULL, 5489ULL, 0xffffffffffffffffULL, 12345678901234ULL}) {
    INFO("seed " << seed);
    std::mt19937_64 standard(seed);
    rmdp::Rng rng(seed);
    bool same = true;
    for (int i = 0; i < 2000; ++i) same &= standard() == rng();  // several twists of 312 words
    CHECK(same);
    standard.seed(seed + 7);
    rng.seed(seed + 7);
    standard.discard(1000);
    rng.discard(1000);
    CHECK(standard() == rng());
  }
  rmdp::Rng a(3), b(3);
  CHECK(a == b);
  a();
  CHECK_FALSE(a == b);
}

TEST_CASE("derive_seed(m, k) is output k + 1 of SplitMix64 seeded with m", "[random]") {
  // The reference outputs of Vigna's splitmix64.c: for seed 0 they start e220a8397b1dcdaf,
  // 6e789e6aa1b965f4, 06c45d188009454f; for seed 1234567, 6457827717110365317, ...
  CHECK(rmdp::derive_seed(0, 0) == 0xE220A8397B1DCDAFULL);
  CHECK(rmdp::derive_seed(0, 1) == 0x6E789E6AA1B965F4ULL);
  CHECK(rmdp::derive_seed(0, 2) == 0x06C45D188009454FULL);
  CHECK(rmdp::derive_seed(1234567, 0) == 6457827717110365317ULL);
  CHECK(rmdp::derive_seed(1234567, 1) == 3203168211198807973ULL);
  CHECK(rmdp::derive_seed(1234567, 2) == 9817491932198370423ULL);
  CHECK(rmdp::derive_seed(1, 0) == 10451216379200822465ULL);
}

TEST_CASE("peek shows the next draw, and take_if takes it or leaves it for the next", "[random]") {
  // Against the plain generator over several twists of 312 words, taking a random half.
  rmdp::Rng peeking(99), plain(99), coin(5);
  std::size_t taken = 0;
  for (int i = 0; i < 3000; ++i) {
    const bool take = (coin() & 1) != 0;
    const std::uint64_t shown = peeking.peek();
    REQUIRE(peeking.peek() == shown);  // peeking twice draws nothing
    peeking.take_if(take);
    if (take) {
      REQUIRE(plain() == shown);
      ++taken;
    }
    REQUIRE(peeking == plain);
  }
  CHECK(taken > 1300);
  CHECK(peeking() == plain());
}

TEST_CASE("uniform_index_if draws as uniform_index when it takes, and nothing when not",
          "[random]") {
  // Ranges of every size up to 2^63, where Lemire's rejection takes further draws on about half
  // of the calls.
  rmdp::Rng conditional(2026), plain(2026), data(17);
  std::size_t rejections = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::size_t n =
        i % 4 == 0 ? (std::size_t{1} << 63) + 1 + (data() >> 2) : 1 + rmdp::uniform_index(data, 9);
    const bool take = rmdp::uniform_index(data, 3) != 0;
    const rmdp::Rng before = conditional;
    const std::size_t got = rmdp::uniform_index_if(conditional, n, take);
    REQUIRE(got < n);
    if (take) {
      rmdp::Rng once = before;
      once();
      rejections += conditional != once;
      REQUIRE(got == rmdp::uniform_index(plain, n));
    }
    REQUIRE(conditional == plain);
  }
  CHECK(rejections > 500);
}
