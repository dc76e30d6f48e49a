#include "rmdp/4_learning/eval/value_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval {
namespace {

// One Bellman optimality backup of every state; fills Q per pair when `q` is given.
Eigen::VectorXd backup(const model::TabularRmdp& model, const Eigen::Ref<const Eigen::VectorXd>& v,
                       std::vector<double>* q) {
  Eigen::VectorXd next = Eigen::VectorXd::Zero(v.size());
  const double gamma = model.discount();
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    double best = -std::numeric_limits<double>::infinity();
    const std::size_t begin = model.pair_begin(s);
    for (std::size_t k = 0; k < model.allowed_actions(s).size(); ++k) {
      double value = 0.0;
      for (const model::Outcome& o : model.outcomes(begin + k))
        value +=
            o.probability * (o.reward + (model.is_terminal(o.state) ? 0.0 : gamma * v[o.state]));
      if (q) (*q)[begin + k] = value;
      best = std::max(best, value);
    }
    next[s] = best;
  }
  return next;
}

}  // namespace

ValueIterationResult value_iteration(const model::TabularRmdp& model, double tolerance,
                                     std::size_t max_iterations) {
  const double gamma = model.discount();
  ValueIterationResult result;
  Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.num_states()));
  for (result.iterations = 1; result.iterations <= max_iterations; ++result.iterations) {
    Eigen::VectorXd next = backup(model, values, nullptr);
    result.residual = (next - values).lpNorm<Eigen::Infinity>();
    values.swap(next);
    result.error_bound = gamma < 1.0 ? gamma / (1.0 - gamma) * result.residual : result.residual;
    if (result.error_bound <= tolerance) break;
  }
  if (result.iterations > max_iterations)
    throw Error("value iteration did not reach the tolerance in " + std::to_string(max_iterations) +
                " iterations");
  result.values.assign(values.data(), values.data() + values.size());
  result.pair_values.assign(model.num_pairs(), 0.0);
  backup(model, values, &result.pair_values);
  result.policy.assign(model.num_states(), 0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    const auto allowed = model.allowed_actions(s);
    if (model.is_terminal(s) || allowed.empty()) continue;
    const auto first =
        result.pair_values.begin() + static_cast<std::ptrdiff_t>(model.pair_begin(s));
    const auto best = std::max_element(first, first + static_cast<std::ptrdiff_t>(allowed.size()));
    result.policy[s] = allowed[static_cast<std::size_t>(best - first)];
  }
  return result;
}

double bellman_optimality_residual(const model::TabularRmdp& model,
                                   std::span<const double> values) {
  const Eigen::Map<const Eigen::VectorXd> v(values.data(),
                                            static_cast<Eigen::Index>(values.size()));
  return (backup(model, v, nullptr) - v).lpNorm<Eigen::Infinity>();
}

}  // namespace rmdp::eval
