#include "rmdp/4_learning/agents/evaluation.hpp"

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/4_learning/learn/greedy_policy.hpp"

namespace rmdp::agents {

eval::PairDistribution greedy_distribution(const model::TabularRmdp& model,
                                           const learn::QFunction& q) {
  return eval::pair_distribution(model, learn::GreedyPolicy(q));
}

namespace {

/// pi(a | s) of the rule of Sections 3.2 and 5.1 for every non-goal s: alpha uniform over
/// greedy_of(sigma(s)), a uniform over A_alpha ∩ A^s, or over A^s when that is empty; uniform
/// over A^s when greedy_of gives no alpha.
template <typename GreedyOf>
eval::PairDistribution grounded_greedy(const abstraction::Abstraction& abstraction,
                                       GreedyOf&& greedy_of) {
  const model::TabularRmdp& model = abstraction.model();
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const std::span<const ActionId> allowed = model.allowed_actions(s);
    if (allowed.empty()) continue;
    double* out = pi.data() + model.pair_begin(s);
    const auto uniform = [&](double mass) {
      for (std::size_t k = 0; k < allowed.size(); ++k)
        out[k] += mass / static_cast<double>(allowed.size());
    };
    const std::span<const abstraction::AbstractActionId> best = greedy_of(abstraction.sigma_of(s));
    if (best.empty()) {
      uniform(1.0);
      continue;
    }
    const double share = 1.0 / static_cast<double>(best.size());
    for (const abstraction::AbstractActionId alpha : best) {
      const std::span<const ActionId> ground = abstraction.allowed_ground_actions(s, alpha);
      if (ground.empty()) {
        uniform(share);
        continue;
      }
      for (const ActionId a : ground) {
        const std::size_t k = static_cast<std::size_t>(
            std::find(allowed.begin(), allowed.end(), a) - allowed.begin());
        out[k] += share / static_cast<double>(ground.size());
      }
    }
    // Tied abstract actions that ground to the same action add their shares 1/k, which can round
    // to a hair above 1; the exact value is 1.
    for (std::size_t k = 0; k < allowed.size(); ++k) out[k] = std::min(out[k], 1.0);
  }
  return pi;
}

}  // namespace

eval::PairDistribution grounded_abstract_distribution(const abstraction::Abstraction& abstraction,
                                                      const learn::QFunction& q_ab) {
  std::vector<abstraction::AbstractActionId> best;
  return grounded_greedy(abstraction, [&](abstraction::AbstractStateId sigma) {
    // The maximisers of Q_ab(sigma, .) among the abstract actions of sigma (non-empty for the sigma
    // of a non-goal state: its instantiable alphas are among them).
    best.clear();
    double top = 0.0;
    for (const abstraction::AbstractActionId alpha : abstraction.abstract_actions(sigma)) {
      const double value = q_ab(sigma, alpha);
      if (best.empty() || value > top) {
        best.assign(1, alpha);
        top = value;
      } else if (value == top) {
        best.push_back(alpha);
      }
    }
    return std::span<const abstraction::AbstractActionId>(best);
  });
}

eval::PairDistribution past_policy_distribution(const abstraction::Abstraction& abstraction,
                                                const PastPolicy& past) {
  if (past.num_states() != abstraction.num_abstract_states())
    throw std::invalid_argument("past_policy_distribution: policy " + past.label() +
                                " is bound to another abstraction");
  return grounded_greedy(abstraction,
                         [&](abstraction::AbstractStateId sigma) { return past.greedy(sigma); });
}

double policy_value(const model::TabularRmdp& model, const eval::PairDistribution& pi) {
  // One evaluator per thread: a learner's greedy policies of one model share a few sparsity
  // patterns, whose LU analysis (and, when the policy is unchanged, the answer) it reuses. Reuse
  // leaves every number as a fresh solve gives it, so results do not depend on the threads.
  thread_local eval::PolicyEvaluator evaluator;
  return eval::initial_value(model, evaluator.evaluate(model, pi));
}

double policy_value(eval::PolicyEvaluator& evaluator, const eval::PairDistribution& pi) {
  const std::vector<double> values = evaluator.evaluate(pi);
  return eval::initial_value(*evaluator.model(), values);
}

}  // namespace rmdp::agents
