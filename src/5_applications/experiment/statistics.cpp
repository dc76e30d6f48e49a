#include "rmdp/5_applications/experiment/statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

namespace rmdp::experiment {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double computed_t_quantile_975(std::size_t degrees_of_freedom) {
  const boost::math::students_t distribution(static_cast<double>(degrees_of_freedom));
  return boost::math::quantile(distribution, 0.975);
}

// A report asks for the same few quantiles once per point of every curve, and each costs
// microseconds: the common ones are computed once (thread-safely, as a function-local static).
constexpr std::size_t tabulated = 256;

}  // namespace

double t_quantile_975(std::size_t degrees_of_freedom) {
  if (degrees_of_freedom == 0) return nan;
  static const std::array<double, tabulated + 1> table = [] {
    std::array<double, tabulated + 1> t{};
    t[0] = nan;
    for (std::size_t df = 1; df <= tabulated; ++df) t[df] = computed_t_quantile_975(df);
    return t;
  }();
  if (degrees_of_freedom <= tabulated) return table[degrees_of_freedom];
  return computed_t_quantile_975(degrees_of_freedom);
}

Estimate estimate(const std::vector<double>& values) {
  Estimate e;
  e.mean = e.sd = e.ci95 = nan;
  double sum = 0.0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++e.n;
  }
  if (e.n == 0) return e;
  const double n = static_cast<double>(e.n);
  e.mean = sum / n;
  if (e.n < 2) return e;
  double squares = 0.0;
  for (double v : values)
    if (!std::isnan(v)) squares += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(squares / (n - 1.0));
  e.ci95 = t_quantile_975(e.n - 1) * e.sd / std::sqrt(n);
  return e;
}

std::vector<Estimate> curve(const std::vector<std::vector<double>>& series, std::size_t window) {
  std::size_t points = 0;
  for (const std::vector<double>& s : series) points = std::max(points, s.size());
  if (window == 0) window = 1;
  const std::size_t before = (window - 1) / 2, after = window - 1 - before;
  std::vector<Estimate> out(points);
  std::vector<double> column(series.size());
  for (std::size_t k = 0; k < points; ++k) {
    const std::size_t lo = k >= before ? k - before : 0, hi = std::min(points - 1, k + after);
    for (std::size_t i = 0; i < series.size(); ++i) {
      // A run's missing points (a shorter run, an episode not evaluated) are left out of its
      // window; a window with no value leaves the run out of this point.
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t j = lo; j <= hi && j < series[i].size(); ++j) {
        if (std::isnan(series[i][j])) continue;
        sum += series[i][j];
        ++count;
      }
      column[i] = count == 0 ? nan : sum / static_cast<double>(count);
    }
    out[k] = estimate(column);
  }
  return out;
}

}  // namespace rmdp::experiment
