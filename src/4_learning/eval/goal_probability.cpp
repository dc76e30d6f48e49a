#include "rmdp/4_learning/eval/goal_probability.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval {

GoalProbabilityResult max_goal_probability(const model::TabularRmdp& model, double tolerance,
                                           std::size_t max_iterations) {
  GoalProbabilityResult result;
  std::vector<double>& p = result.probabilities;
  p.assign(model.num_states(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s)
    if (model.is_goal(s)) p[s] = 1.0;
  bool converged = model.num_states() == 0;
  for (result.iterations = 1; !converged && result.iterations <= max_iterations;
       ++result.iterations) {
    double change = 0.0;
    for (StateId s = 0; s < model.num_states(); ++s) {
      if (model.is_terminal(s)) continue;  // a goal (1), or an end that is not one (0)
      double best = 0.0;
      const std::size_t begin = model.pair_begin(s);
      for (std::size_t k = 0; k < model.allowed_actions(s).size(); ++k) {
        double value = 0.0;
        for (const model::Outcome& o : model.outcomes(begin + k))
          value += o.probability * p[o.state];
        best = std::max(best, value);
      }
      // Rounding may carry a sum of probabilities a hair past 1.
      best = std::min(best, 1.0);
      change = std::max(change, std::abs(best - p[s]));
      p[s] = best;
    }
    result.last_change = change;
    converged = change <= tolerance;
    if (converged) break;
  }
  if (!converged)
    throw Error("the goal probability iteration did not reach the tolerance in " +
                std::to_string(max_iterations) + " iterations");
  const auto b0 = model.initial_distribution();
  for (StateId s = 0; s < b0.size() && s < p.size(); ++s) result.from_initial += b0[s] * p[s];
  return result;
}

}  // namespace rmdp::eval
