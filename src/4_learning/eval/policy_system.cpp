#include "policy_system.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval::detail {

void check_distribution(const model::TabularRmdp& model, const PairDistribution& pi) {
  if (pi.size() != model.num_pairs())
    throw Error("policy has " + std::to_string(pi.size()) + " pair probabilities, the model has " +
                std::to_string(model.num_pairs()) + " pairs");
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    double sum = 0.0;
    for (std::size_t p = model.pair_begin(s);
         p < model.pair_begin(s) + model.allowed_actions(s).size(); ++p) {
      if (!(pi[p] >= 0.0 && pi[p] <= 1.0))
        throw Error("policy: pi(a|s) = " + std::to_string(pi[p]) + " in state " +
                    std::to_string(s) + " is not a probability");
      sum += pi[p];
    }
    if (std::abs(sum - 1.0) > 1e-9)
      throw Error("policy: pi(.|s) sums to " + std::to_string(sum) + " in state " +
                  std::to_string(s));
  }
}

Eigen::VectorXd expected_reward(const model::TabularRmdp& model, const PairDistribution& pi) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.num_states()));
  for_each_weighted_outcome(
      model, pi, [&](StateId s, StateId, double w, double reward) { r[s] += w * reward; });
  return r;
}

Eigen::VectorXd expected_next(const model::TabularRmdp& model, const PairDistribution& pi,
                              const Eigen::Ref<const Eigen::VectorXd>& v) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
  for_each_weighted_outcome(model, pi, [&](StateId s, StateId next, double w, double) {
    if (!model.is_terminal(next)) out[s] += w * v[next];
  });
  return out;
}

PolicySystem policy_system(const model::TabularRmdp& model, const PairDistribution& pi) {
  check_distribution(model, pi);
  const auto n = static_cast<Eigen::Index>(model.num_states());
  const double gamma = model.discount();
  PolicySystem system;
  system.reward = Eigen::VectorXd::Zero(n);
  std::vector<double> row_sum(model.num_states(), 0.0);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(model.num_transitions() + model.num_states());
  for (Eigen::Index s = 0; s < n; ++s) entries.emplace_back(s, s, 1.0);
  for_each_weighted_outcome(model, pi, [&](StateId s, StateId next, double w, double reward) {
    system.reward[s] += w * reward;
    if (model.is_terminal(next)) return;
    entries.emplace_back(s, next, -gamma * w);
    row_sum[s] += w;
  });
  system.matrix.resize(n, n);
  system.matrix.setFromTriplets(entries.begin(), entries.end());  // sums duplicates
  system.matrix.makeCompressed();
  const double largest = row_sum.empty() ? 0.0 : *std::max_element(row_sum.begin(), row_sum.end());
  system.contraction = gamma * largest;
  return system;
}

}  // namespace rmdp::eval::detail
