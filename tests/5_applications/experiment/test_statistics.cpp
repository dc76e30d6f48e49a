// Estimates over runs: Student's t quantiles, mean, sd and the 95% half-width, smoothed curves.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "rmdp/5_applications/experiment/statistics.hpp"

using rmdp::experiment::curve;
using rmdp::experiment::estimate;
using rmdp::experiment::Estimate;
using rmdp::experiment::t_quantile_975;

namespace {
constexpr double missing = std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("t quantiles equal the tables' values", "[statistics]") {
  // Student's t table, two-sided 95%.
  CHECK(t_quantile_975(1) == Approx(12.7062).epsilon(1e-5));
  CHECK(t_quantile_975(2) == Approx(4.30265).epsilon(1e-5));
  CHECK(t_quantile_975(4) == Approx(2.77645).epsilon(1e-5));
  CHECK(t_quantile_975(10) == Approx(2.22814).epsilon(1e-5));
  CHECK(t_quantile_975(29) == Approx(2.04523).epsilon(1e-5));
  CHECK(t_quantile_975(100000) == Approx(1.95997).epsilon(1e-4));
  CHECK(std::isnan(t_quantile_975(0)));
}

TEST_CASE("an estimate is the mean, the sample sd and t sd / sqrt(n)", "[statistics]") {
  const Estimate e = estimate({1.0, 2.0, 3.0, 4.0, 5.0});
  CHECK(e.n == 5);
  CHECK(e.mean == Approx(3.0));
  CHECK(e.sd == Approx(std::sqrt(2.5)));
  // By hand: 2.776445 * 1.5811388 / 2.2360680.
  CHECK(e.ci95 == Approx(1.963243).epsilon(1e-6));
}

TEST_CASE("an estimate leaves NaN out and is NaN where undefined", "[statistics]") {
  const Estimate two = estimate({missing, 2.0, 4.0, missing});
  CHECK(two.n == 2);
  CHECK(two.mean == Approx(3.0));
  CHECK(two.sd == Approx(std::sqrt(2.0)));
  CHECK(two.ci95 == Approx(12.7062 * std::sqrt(2.0) / std::sqrt(2.0)).epsilon(1e-5));

  const Estimate one = estimate({7.0});
  CHECK(one.n == 1);
  CHECK(one.mean == 7.0);
  CHECK(std::isnan(one.sd));
  CHECK(std::isnan(one.ci95));

  const Estimate none = estimate({missing});
  CHECK(none.n == 0);
  CHECK(std::isnan(none.mean));
}

TEST_CASE("a curve smooths every run over a centred window, clipped at the ends", "[statistics]") {
  const std::vector<std::vector<double>> series{{1, 2, 3, 4, 5}, {3, 4, 5, 6, 7}};
  const std::vector<Estimate> raw = curve(series, 1);
  REQUIRE(raw.size() == 5);
  CHECK(raw[0].mean == Approx(2.0));
  CHECK(raw[4].mean == Approx(6.0));
  CHECK(raw[0].sd == Approx(std::sqrt(2.0)));

  const std::vector<Estimate> three = curve(series, 3);
  REQUIRE(three.size() == 5);
  CHECK(three[0].mean == Approx((1.5 + 3.5) / 2));  // clipped: (1+2)/2 and (3+4)/2
  CHECK(three[2].mean == Approx((3.0 + 5.0) / 2));
  CHECK(three[4].mean == Approx((4.5 + 6.5) / 2));

  // An even window reaches one point further ahead than back.
  const std::vector<Estimate> two = curve(series, 2);
  CHECK(two[0].mean == Approx((1.5 + 3.5) / 2));
  CHECK(two[4].mean == Approx((5.0 + 7.0) / 2));
}

TEST_CASE("a curve leaves missing points out of windows and runs", "[statistics]") {
  // The second run is shorter and was not evaluated at point 1.
  const std::vector<std::vector<double>> series{{1, 2, 3}, {5, missing}};
  const std::vector<Estimate> raw = curve(series, 1);
  REQUIRE(raw.size() == 3);
  CHECK(raw[0].n == 2);
  CHECK(raw[1].n == 1);
  CHECK(raw[1].mean == 2.0);
  CHECK(raw[2].n == 1);
  const std::vector<Estimate> three = curve(series, 3);
  CHECK(three[1].n == 2);
  CHECK(three[1].mean == Approx((2.0 + 5.0) / 2));
}
