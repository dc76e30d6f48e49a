#include "rmdp/agents/evaluation.hpp"

#include <algorithm>
#include <span>

#include "rmdp/learn/greedy_policy.hpp"

namespace rmdp::agents {

eval::PairDistribution greedy_distribution(const core::TabularRmdp& model, const learn::QFunction& q) {
  return eval::pair_distribution(model, learn::GreedyPolicy(q));
}

eval::PairDistribution grounded_abstract_distribution(const abstraction::Abstraction& abstraction,
                                                      const learn::QFunction& q_ab) {
  const core::TabularRmdp& model = abstraction.model();
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  std::vector<abstraction::AbstractActionId> best;
  for (core::StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    const std::span<const core::ActionId> allowed = model.allowed_actions(s);
    if (allowed.empty()) continue;
    double* out = pi.data() + model.pair_begin(s);
    const abstraction::AbstractStateId sigma = abstraction.sigma_of(s);
    const std::span<const abstraction::AbstractActionId> alphas = abstraction.abstract_actions(sigma);
    best.clear();
    double top = 0.0;
    for (const abstraction::AbstractActionId alpha : alphas) {
      const double value = q_ab(sigma, alpha);
      if (best.empty() || value > top) {
        best.assign(1, alpha);
        top = value;
      } else if (value == top) {
        best.push_back(alpha);
      }
    }
    // A non-goal s has an instantiable alpha, which is among the abstract actions of its sigma.
    const double share = 1.0 / static_cast<double>(best.size());
    for (const abstraction::AbstractActionId alpha : best) {
      const std::span<const core::ActionId> ground = abstraction.allowed_ground_actions(s, alpha);
      if (ground.empty()) {
        for (std::size_t k = 0; k < allowed.size(); ++k) out[k] += share / static_cast<double>(allowed.size());
        continue;
      }
      for (const core::ActionId a : ground) {
        const std::size_t k = static_cast<std::size_t>(std::find(allowed.begin(), allowed.end(), a) - allowed.begin());
        out[k] += share / static_cast<double>(ground.size());
      }
    }
  }
  return pi;
}

double policy_value(const core::TabularRmdp& model, const eval::PairDistribution& pi) {
  return eval::initial_value(model, eval::evaluate_policy(model, pi));
}

}  // namespace rmdp::agents
