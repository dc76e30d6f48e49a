#pragma once
// MAXPROB: the largest probability, over all policies, of ever reaching a goal, the measure that
// probabilistic planners (and the planning competitions) report beside or instead of values.

#include <cstddef>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::eval {

/// P*(s) per state and its expectation under b0.
struct GoalProbabilityResult {
  /// P*(s) per state: 1 in goals, 0 in terminal states that are not goals and where no action is
  /// allowed.
  std::vector<double> probabilities;
  double from_initial = 0.0;  ///< sum_s b0(s) P*(s)
  double last_change = 0.0;   ///< ||P_k - P_{k-1}|| of the last sweep
  std::size_t iterations = 0;
};

/// Value iteration P_{k+1}(s) = max_{a in A^s} sum_s' T(s, a, s') P_k(s') from P_0 = 0 outside
/// goals, with P = 1 in goals and P = 0 in the other terminal states (the episode ends there) and
/// in states without an allowed action; undiscounted, rewards
/// ignored. The sweeps are Gauss-Seidel (each uses the values already updated in it).
///
/// Stopping rule: the first sweep whose largest change is at most `tolerance`. Each P_k is a lower
/// bound of P* (the iteration rises monotonically to it from below), so the result never claims
/// more than is reachable; the change between sweeps is not in general a bound on the remaining
/// gap (a loop left with a tiny probability per step converges slowly), which is why the
/// tolerance's default is small. Throws rmdp::Error if max_iterations is reached first.
GoalProbabilityResult max_goal_probability(const model::TabularRmdp& model,
                                           double tolerance = 1e-12,
                                           std::size_t max_iterations = 10'000'000);

}  // namespace rmdp::eval
