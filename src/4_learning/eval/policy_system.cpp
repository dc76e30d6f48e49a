#include "policy_system.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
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

void build_policy_system(const model::TabularRmdp& model, const PairDistribution& pi,
                         PolicySystem& system) {
  check_distribution(model, pi);
  const auto n = static_cast<Eigen::Index>(model.num_states());
  const double gamma = model.discount();
  system.reward.setZero(n);
  system.outer.assign(model.num_states() + 1, 0);
  system.inner.clear();
  system.values.clear();
  system.contraction = 0.0;
  if (n == 0) return;
  // Row by row, each row's entries summed in the order of the transitions, starting from the
  // diagonal's 1: the sums Eigen's setFromTriplets forms from the triplets (s, s, 1) for every s
  // followed by (s, s', -gamma w) in transition order, so the LU sees the same matrix bit for bit,
  // built without sorting all triplets.
  auto& row = system.row;
  StateId current = 0;
  double row_sum = 0.0, largest = 0.0;
  const auto close_row = [&] {
    std::sort(row.begin(), row.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [column, value] : row) {
      system.inner.push_back(column);
      system.values.push_back(value);
    }
    system.outer[current + 1] = static_cast<int>(system.inner.size());
    largest = std::max(largest, row_sum);
  };
  const auto open_row = [&](StateId s) {
    row.assign(1, {static_cast<int>(s), 1.0});
    row_sum = 0.0;
    current = s;
  };
  open_row(0);
  for_each_weighted_outcome(model, pi, [&](StateId s, StateId next, double w, double reward) {
    while (current < s) {
      close_row();
      open_row(current + 1);
    }
    system.reward[s] += w * reward;
    if (model.is_terminal(next)) return;
    row_sum += w;
    const int column = static_cast<int>(next);
    const double value = -gamma * w;
    const auto same = std::find_if(row.begin(), row.end(),
                                   [&](const auto& entry) { return entry.first == column; });
    if (same == row.end())
      row.emplace_back(column, value);
    else
      same->second += value;
  });
  while (true) {
    close_row();
    if (current + 1 >= model.num_states()) break;
    open_row(current + 1);
  }
  system.contraction = gamma * largest;
}

}  // namespace rmdp::eval::detail
