#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rmdp/4_learning/learn/eligibility_traces.hpp"

using rmdp::learn::ReplacingTraces;

namespace {

// Full-table replacing traces, Algorithm 1 written out.
struct FullTraces {
  std::vector<double> eta;
  double decay;
  void visit(std::size_t x) {
    for (double& e : eta) e *= decay;
    eta[x] = 1.0;
  }
};

}  // namespace

TEST_CASE("exact traces equal the full table bit for bit", "[traces]") {
  const double decay = 0.95 * 0.9;
  ReplacingTraces sparse(6, decay, 0.0);
  FullTraces full{std::vector<double>(6, 0.0), decay};
  CHECK(sparse.window() == ReplacingTraces::unbounded);
  const std::vector<std::size_t> visits{0, 1, 0, 2, 2, 5, 1, 3, 4, 0, 0, 1, 2, 3, 4, 5, 5, 5};
  for (std::size_t x : visits) {
    sparse.visit(x);
    full.visit(x);
    for (std::size_t i = 0; i < 6; ++i) REQUIRE(sparse.trace(i) == full.eta[i]);
    // add_to applies exactly scale * eta to every pair (and garbage only to the sinks).
    std::vector<double> q(6 + ReplacingTraces::sink_slots, 0.0), expected(6, 0.0);
    sparse.add_to(q.data(), 0.5);
    for (std::size_t i = 0; i < 6; ++i) expected[i] = 0.5 * full.eta[i];
    for (std::size_t i = 0; i < 6; ++i) REQUIRE(q[i] == expected[i]);
  }
}

TEST_CASE("clear resets every trace to zero", "[traces]") {
  ReplacingTraces t(3, 0.5, 0.0);
  t.visit(0);
  t.visit(1);
  t.clear();
  for (std::size_t i = 0; i < 3; ++i) CHECK(t.trace(i) == 0.0);
  CHECK(t.active_slots() == 0);
  t.visit(2);
  CHECK(t.trace(2) == 1.0);
  CHECK(t.trace(1) == 0.0);
}

TEST_CASE("a cut-off drops exactly the traces below it", "[traces]") {
  const double decay = 0.855, cutoff = 1e-4;
  ReplacingTraces t(1000, decay, cutoff);
  // decay^k >= 1e-4 for k <= 58 (0.855^58 = 1.1e-4, 0.855^59 = 9.7e-5).
  CHECK(t.window() == 59);
  FullTraces full{std::vector<double>(1000, 0.0), decay};
  for (std::size_t step = 0; step < 700; ++step) {
    const std::size_t x = (step * 7919) % 97;  // revisits, so superseded slots occur
    t.visit(x);
    full.visit(x);
  }
  for (std::size_t i = 0; i < 1000; ++i) {
    const double expected = full.eta[i] >= cutoff ? full.eta[i] : 0.0;
    REQUIRE(t.trace(i) == expected);
  }
  std::vector<double> q(1000 + ReplacingTraces::sink_slots, 0.0);
  t.add_to(q.data(), 1.0);
  for (std::size_t i = 0; i < 1000; ++i)
    REQUIRE(q[i] == (full.eta[i] >= cutoff ? full.eta[i] : 0.0));
}

TEST_CASE("decay 0 keeps only the last visit", "[traces]") {
  ReplacingTraces t(4, 0.0, 1e-4);
  CHECK(t.window() == 1);
  t.visit(1);
  t.visit(2);
  CHECK(t.trace(1) == 0.0);
  CHECK(t.trace(2) == 1.0);
}

TEST_CASE("invalid trace parameters are rejected", "[traces]") {
  CHECK_THROWS_AS(ReplacingTraces(3, 1.5, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(ReplacingTraces(3, 0.5, -1.0), std::invalid_argument);
}

TEST_CASE("table storage: large tables start on a 2 MiB boundary, small ones anywhere, all usable",
          "[traces]") {
  for (const std::size_t bytes :
       {std::size_t{64}, std::size_t{4} << 20, (std::size_t{9} << 20) + 8}) {
    INFO(bytes << " bytes");
    void* p = rmdp::learn::detail::allocate_table(bytes);
    REQUIRE(p != nullptr);
#if defined(__linux__)
    if (bytes >= (std::size_t{4} << 20))
      CHECK(reinterpret_cast<std::uintptr_t>(p) % (std::size_t{2} << 20) == 0);
#endif
    auto* words = static_cast<std::uint64_t*>(p);
    const std::size_t n = bytes / sizeof(std::uint64_t);
    for (std::size_t i = 0; i < n; ++i) words[i] = i * 3;
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += words[i];
    CHECK(sum == 3 * (n * (n - 1) / 2));
    rmdp::learn::detail::free_table(p, bytes);
  }
  // A trace table past 4 MiB: the traces behave as on a small one.
  ReplacingTraces traces(std::size_t{1} << 20, 0.5, 0.0);
  traces.visit(7);
  traces.visit((std::size_t{1} << 20) - 1);
  CHECK(traces.trace(7) == 0.5);
  CHECK(traces.trace((std::size_t{1} << 20) - 1) == 1.0);
  CHECK(traces.trace(8) == 0.0);
}
