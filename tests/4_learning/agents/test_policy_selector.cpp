// S2L-RL's policy choice (Algorithm 4): the selection frequencies follow the softmax of tau W on a
// scripted sequence of returns.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/4_learning/agents/policy_selector.hpp"

using rmdp::Rng;
using rmdp::agents::PolicySelector;

TEST_CASE("W is the mean discounted return of each policy and tau rises by delta_tau per episode",
          "[s2l][selector]") {
  PolicySelector selector(3, 0.0, 0.5);
  CHECK(selector.value(0) == 0.0);
  const std::vector<double> p0 = selector.probabilities();
  for (double p : p0) CHECK(p == Approx(1.0 / 3.0));
  selector.record(0, 0.4);
  selector.record(0, 0.2);
  selector.record(2, 0.9);
  CHECK(selector.value(0) == Approx(0.3));
  CHECK(selector.value(1) == 0.0);  // never followed: W stays at its initial 0
  CHECK(selector.value(2) == Approx(0.9));
  CHECK(selector.count(0) == 2);
  CHECK(selector.count(2) == 1);
  CHECK(selector.temperature() == Approx(1.5));
  const std::vector<double> p = selector.probabilities();
  const double z = std::exp(1.5 * 0.3) + std::exp(0.0) + std::exp(1.5 * 0.9);
  CHECK(p[0] == Approx(std::exp(1.5 * 0.3) / z));
  CHECK(p[1] == Approx(1.0 / z));
  CHECK(p[2] == Approx(std::exp(1.5 * 0.9) / z));
}

TEST_CASE("selection frequencies follow the softmax of tau W along a scripted W sequence",
          "[s2l][selector]") {
  const std::uint64_t seed = 20261213;
  INFO("seed " << seed);
  Rng rng(seed);
  // Four policies; after each block of scripted returns the empirical frequencies of 40000 draws
  // must match the softmax within 5 standard errors.
  PolicySelector selector(4, 2.0, 0.0);
  const std::vector<std::vector<double>> blocks{
      {0.1, 0.5, 0.2, 0.0}, {0.3, 0.1, 0.9, 0.4}, {0.8, 0.8, 0.1, 0.6}};
  for (const std::vector<double>& returns : blocks) {
    for (std::size_t j = 0; j < returns.size(); ++j) selector.record(j, returns[j]);
    const std::vector<double> p = selector.probabilities();
    double total = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      total += p[j];
      CHECK(p[j] == Approx(std::exp(2.0 * selector.value(j)) / [&] {
              double z = 0.0;
              for (std::size_t k = 0; k < p.size(); ++k) z += std::exp(2.0 * selector.value(k));
              return z;
            }()));
    }
    CHECK(total == Approx(1.0));
    const int n = 40000;
    std::vector<int> hits(p.size(), 0);
    for (int i = 0; i < n; ++i) ++hits[selector.select(rng)];
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double se = std::sqrt(p[j] * (1.0 - p[j]) / n);
      INFO("policy " << j << " p " << p[j] << " frequency " << static_cast<double>(hits[j]) / n);
      CHECK(std::abs(static_cast<double>(hits[j]) / n - p[j]) < 5.0 * se + 1e-12);
    }
  }
}

TEST_CASE("a large tau W does not overflow the softmax", "[s2l][selector]") {
  PolicySelector selector(2, 1e6, 0.0);
  selector.record(0, 1.0);
  const std::vector<double> p = selector.probabilities();
  CHECK(p[0] == Approx(1.0));
  CHECK(p[1] == Approx(0.0).margin(1e-300));
  Rng rng(7);
  for (int i = 0; i < 100; ++i) CHECK(selector.select(rng) == 0);
}

TEST_CASE("bad selector settings are rejected", "[s2l][selector]") {
  CHECK_THROWS_AS(PolicySelector(0, 0.0, 0.05), std::invalid_argument);
  // The temperatures are S2L-RL's settings, named as such.
  CHECK_THROWS_AS(PolicySelector(2, std::nan(""), 0.05), rmdp::SettingsError);
  CHECK_THROWS_WITH(PolicySelector(2, 0.0, std::numeric_limits<double>::infinity()),
                    "S2lParameters::temperature_step must be finite, got inf");
  try {
    PolicySelector(2, std::nan(""), std::nan(""));
    FAIL("a NaN temperature was accepted");
  } catch (const rmdp::SettingsError& e) {
    CHECK(e.setting() == "S2lParameters::initial_temperature");
  }
}
