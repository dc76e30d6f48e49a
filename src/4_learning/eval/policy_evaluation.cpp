#include "rmdp/4_learning/eval/policy_evaluation.hpp"

#include <cmath>
#include <string>

#include <Eigen/SparseCore>

#include "policy_system.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval {

using detail::check_distribution;
using detail::expected_next;
using detail::expected_reward;

PairDistribution deterministic_distribution(const model::TabularRmdp& model,
                                            std::span<const ActionId> action) {
  if (action.size() != model.num_states())
    throw Error("deterministic policy: " + std::to_string(action.size()) + " actions for " +
                std::to_string(model.num_states()) + " states");
  PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const std::size_t p = model.pair_index(s, action[s]);
    if (p == model.num_pairs())
      throw Error("deterministic policy: action " + std::to_string(action[s]) +
                  " is not allowed in state " + std::to_string(s));
    pi[p] = 1.0;
  }
  return pi;
}

namespace {

std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::Map<const Eigen::VectorXd> as_vector(std::span<const double> values) {
  return {values.data(), static_cast<Eigen::Index>(values.size())};
}

}  // namespace

std::vector<double> evaluate_policy(const model::TabularRmdp& model, const PairDistribution& pi,
                                    const EvaluationSettings& settings) {
  EvaluationSettings once = settings;
  once.cached_patterns = 0;  // nothing to reuse in one solve
  return PolicyEvaluator(once).evaluate(model, pi);
}

std::vector<double> evaluate_policy_iteratively(const model::TabularRmdp& model,
                                                const PairDistribution& pi, double tolerance,
                                                std::size_t max_iterations) {
  check_distribution(model, pi);
  const Eigen::VectorXd r = expected_reward(model, pi);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(r.size());
  for (std::size_t k = 0; k < max_iterations; ++k) {
    Eigen::VectorXd next = r + model.discount() * expected_next(model, pi, v);
    const double change = (next - v).lpNorm<Eigen::Infinity>();
    v.swap(next);
    if (change <= tolerance) return to_vector(v);
  }
  throw Error("iterative policy evaluation did not converge in " + std::to_string(max_iterations) +
              " iterations");
}

double initial_value(const model::TabularRmdp& model, std::span<const double> values) {
  const auto b0 = model.initial_distribution();
  double v = 0.0;
  for (std::size_t s = 0; s < b0.size(); ++s) v += b0[s] * values[s];
  return v;
}

double bellman_residual(const model::TabularRmdp& model, const PairDistribution& pi,
                        std::span<const double> values) {
  check_distribution(model, pi);
  const Eigen::Map<const Eigen::VectorXd> v = as_vector(values);
  Eigen::VectorXd lhs = expected_reward(model, pi) + model.discount() * expected_next(model, pi, v);
  for (StateId s = 0; s < model.num_states(); ++s)
    if (model.is_terminal(s)) lhs[s] = 0.0;
  return (lhs - v).lpNorm<Eigen::Infinity>();
}

}  // namespace rmdp::eval
