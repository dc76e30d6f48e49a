#include "rmdp/4_learning/eval/policy_evaluation.hpp"

#include <cmath>
#include <string>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval {
namespace {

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

// Calls f(s, s', probability pi(a|s) T(s,a,s'), reward) for every non-goal transition under pi.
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

Eigen::VectorXd expected_reward(const model::TabularRmdp& model, const PairDistribution& pi) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.num_states()));
  for_each_weighted_outcome(
      model, pi, [&](StateId s, StateId, double w, double reward) { r[s] += w * reward; });
  return r;
}

// (P_pi V)(s), with goal states contributing V = 0.
Eigen::VectorXd expected_next(const model::TabularRmdp& model, const PairDistribution& pi,
                              const Eigen::Ref<const Eigen::VectorXd>& v) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
  for_each_weighted_outcome(model, pi, [&](StateId s, StateId next, double w, double) {
    if (!model.is_terminal(next)) out[s] += w * v[next];
  });
  return out;
}

}  // namespace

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

std::vector<double> evaluate_policy(const model::TabularRmdp& model, const PairDistribution& pi) {
  check_distribution(model, pi);
  const auto n = static_cast<Eigen::Index>(model.num_states());
  const double gamma = model.discount();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(model.num_transitions() + model.num_states());
  for (Eigen::Index s = 0; s < n; ++s) entries.emplace_back(s, s, 1.0);
  for_each_weighted_outcome(model, pi, [&](StateId s, StateId next, double w, double) {
    if (!model.is_terminal(next)) entries.emplace_back(s, next, -gamma * w);
  });
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());  // sums duplicates
  a.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(a);
  if (solver.info() != Eigen::Success)
    throw Error("policy evaluation: factorisation of I - gamma P_pi failed");
  Eigen::VectorXd v = solver.solve(expected_reward(model, pi));
  if (solver.info() != Eigen::Success) throw Error("policy evaluation: the linear solve failed");
  for (Eigen::Index s = 0; s < n; ++s)
    if (model.is_terminal(static_cast<StateId>(s))) v[s] = 0.0;
  return to_vector(v);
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
