#pragma once
// Estimates over independent runs: mean, standard deviation and the 95% confidence half-width
// from Student's t with n - 1 degrees of freedom (docs/experiments.md, "Report").

#include <cstddef>
#include <vector>

namespace rmdp::experiment {

struct Estimate {
  std::size_t n = 0;
  double mean = 0.0;  ///< NaN when n = 0
  double sd = 0.0;    ///< sample standard deviation; NaN when n < 2
  double ci95 = 0.0;  ///< t_{0.975, n-1} sd / sqrt(n); NaN when n < 2
};

/// t_{0.975, df}: the 97.5% quantile of Student's t with `df` degrees of freedom (Boost.Math);
/// NaN for df = 0.
double t_quantile_975(std::size_t degrees_of_freedom);

/// The estimate of the values' mean; NaN values are left out.
Estimate estimate(const std::vector<double>& values);

/// Per-run series (runs x points) -> per-point estimates over runs; each run's series is first
/// averaged over a centred window of `window` points (clipped at both ends; 1 = none).
std::vector<Estimate> curve(const std::vector<std::vector<double>>& series, std::size_t window);

}  // namespace rmdp::experiment
