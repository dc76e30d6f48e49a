#pragma once
// The linear system (I - gamma P_pi) V = R_pi of a policy, shared by the evaluators of this
// module (private to it: Eigen stays out of the public headers).

#include <utility>
#include <vector>

#include <Eigen/SparseCore>

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/4_learning/eval/policy_evaluator.hpp"

namespace rmdp::eval::detail {

/// Throws rmdp::Error unless pi has one probability per pair and sums to 1 (1e-9) in every state
/// that is not terminal.
void check_distribution(const model::TabularRmdp& model, const PairDistribution& pi);

/// Calls f(s, s', probability pi(a|s) T(s,a,s'), reward) for every transition under pi from a
/// state that is not terminal, in state, pair and outcome order.
template <class F>
void for_each_weighted_outcome(const model::TabularRmdp& model, const PairDistribution& pi, F&& f) {
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const std::size_t begin = model.pair_begin(s);
    for (std::size_t k = 0; k < model.allowed_actions(s).size(); ++k) {
      const double w = pi[begin + k];
      if (w == 0.0) continue;
      for (const model::Outcome& o : model.outcomes(begin + k))
        f(s, o.state, w * o.probability, o.reward);
    }
  }
}

/// R_pi(s) = sum_a pi(a|s) sum_s' T(s,a,s') reward(s,a,s'); 0 in terminal states.
Eigen::VectorXd expected_reward(const model::TabularRmdp& model, const PairDistribution& pi);

/// (P_pi V)(s), with terminal states contributing V = 0.
Eigen::VectorXd expected_next(const model::TabularRmdp& model, const PairDistribution& pi,
                              const Eigen::Ref<const Eigen::VectorXd>& v);

/// I - gamma P_pi as compressed row-major arrays (terminal successors dropped, duplicates summed,
/// columns increasing in each row), R_pi, and q = gamma * max_s sum_s' P_pi(s, s') over successors
/// that are not terminal. Kept by an evaluator between solves, so that building a system
/// allocates nothing once the buffers have grown.
struct PolicySystem {
  std::vector<int> outer;
  std::vector<int> inner;
  std::vector<double> values;
  Eigen::VectorXd reward;
  double contraction = 0.0;
  std::vector<std::pair<int, double>> row;  // scratch: the row being summed

  Eigen::Index size() const { return reward.size(); }
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> view() const {
    return {size(),       size(),       static_cast<Eigen::Index>(inner.size()),
            outer.data(), inner.data(), values.data()};
  }
};

/// Builds the system of pi into `system` (pi checked first).
void build_policy_system(const model::TabularRmdp& model, const PairDistribution& pi,
                         PolicySystem& system);

}  // namespace rmdp::eval::detail
