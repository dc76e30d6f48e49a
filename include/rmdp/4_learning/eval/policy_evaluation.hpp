#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/4_learning/eval/policy_evaluator.hpp"
#include "rmdp/4_learning/learn/policy.hpp"

namespace rmdp::eval {

/// pi(. | s) of `policy` for every state of `model` that is not terminal (is_terminal), as a
/// PairDistribution.
template <learn::Policy P>
PairDistribution pair_distribution(const model::TabularRmdp& model, const P& policy) {
  PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const auto allowed = model.allowed_actions(s);
    policy.distribution(s, allowed,
                        std::span<double>(pi.data() + model.pair_begin(s), allowed.size()));
  }
  return pi;
}

/// The deterministic policy s -> action[s] as a PairDistribution (throws rmdp::Error when
/// action[s] is not allowed in a state s that is not terminal).
PairDistribution deterministic_distribution(const model::TabularRmdp& model,
                                            std::span<const ActionId> action);

/// Exact V^pi of Equation (1) per state (one value per state): the sparse linear solve (I - gamma
/// P_pi) V = R_pi, with R_pi(s) = sum_a pi(a|s) sum_s' T(s,a,s') (R(s') + R(s,a,s')), and V = 0 in
/// goal and terminal states (the episode has ended there: R(g) is paid once, on entry). Uses the
/// model's gamma; the horizon H is not part of Equation (1). The method follows `settings`
/// (PolicyEvaluator): by default a sparse LU up to 2000 states, above that an iterative solver
/// whose answer is within 1e-9 * |V|_inf of V^pi in every state. A caller that evaluates many
/// policies of one model keeps a PolicyEvaluator instead, which reuses the LU's symbolic analysis.
/// Throws rmdp::Error when pi is not a distribution over A^s (1e-9).
std::vector<double> evaluate_policy(const model::TabularRmdp& model, const PairDistribution& pi,
                                    const EvaluationSettings& settings = {});

/// The same V^pi by iterating V <- R_pi + gamma P_pi V until the sup-norm change is below
/// `tolerance` (a cross-check of the linear solve).
std::vector<double> evaluate_policy_iteratively(const model::TabularRmdp& model,
                                                const PairDistribution& pi,
                                                double tolerance = 1e-13,
                                                std::size_t max_iterations = 1000000);

/// The scalar V^pi = sum_s b0(s) V^pi(s) of Equation (1).
double initial_value(const model::TabularRmdp& model, std::span<const double> values);

/// Sup-norm of the Bellman residual of V for policy pi: max_s |R_pi(s) + gamma (P_pi V)(s) - V(s)|.
double bellman_residual(const model::TabularRmdp& model, const PairDistribution& pi,
                        std::span<const double> values);

}  // namespace rmdp::eval
