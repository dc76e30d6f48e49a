// DistinctReplacingTraces holds the same traces as ReplacingTraces, value for value: the same
// updates applied to two tables give bit-identical tables, with and without the cut-off.

#include <catch2/catch.hpp>

#include <vector>

#include "rmdp/core/random.hpp"
#include "rmdp/learn/distinct_replacing_traces.hpp"
#include "rmdp/learn/eligibility_traces.hpp"

using rmdp::Rng;
using rmdp::uniform_index;
using rmdp::uniform_real;

TEST_CASE("distinct-pair traces update a table exactly as the sliding window does", "[traces][distinct]") {
  for (const double cutoff : {0.0, 1e-4, 0.05}) {
    const std::uint64_t seed = 77;
    INFO("cut-off " << cutoff << ", seed " << seed);
    const std::size_t entries = 12;  // few pairs that recur, as on the abstract level
    rmdp::learn::ReplacingTraces window(entries, 0.95 * 0.9, cutoff);
    rmdp::learn::DistinctReplacingTraces distinct(entries, 0.95 * 0.9, cutoff);
    std::vector<double> a(entries + rmdp::learn::ReplacingTraces::sink_slots, 0.0), b(entries, 0.0);
    Rng rng(seed);
    for (int episode = 0; episode < 30; ++episode) {
      window.clear();
      distinct.clear();
      const std::size_t steps = 1 + uniform_index(rng, 120);
      for (std::size_t t = 0; t < steps; ++t) {
        const std::size_t entry = uniform_index(rng, entries);
        const double scale = uniform_real(rng) - 0.5;
        window.visit(entry);
        distinct.visit(entry);
        window.add_to(a.data(), scale);
        distinct.add_to(b.data(), scale);
        for (std::size_t x = 0; x < entries; ++x) {
          REQUIRE(a[x] == b[x]);
          REQUIRE(window.trace(x) == distinct.trace(x));
        }
      }
      CHECK(distinct.live_pairs() <= entries);
    }
  }
}

TEST_CASE("distinct-pair traces reject a bad decay or cut-off", "[traces][distinct]") {
  CHECK_THROWS_AS(rmdp::learn::DistinctReplacingTraces(4, 1.5, 1e-4), std::invalid_argument);
  CHECK_THROWS_AS(rmdp::learn::DistinctReplacingTraces(4, 0.5, 1.0), std::invalid_argument);
}
