#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::eval {

/// V*, Q* and a greedy optimal policy of a TabularRmdp.
struct ValueIterationResult {
  std::vector<double> values;       ///< V*(s) per state; 0 in goal and terminal states
  std::vector<double> pair_values;  ///< Q*(s, a) per model pair
  std::vector<ActionId>
      policy;  ///< a greedy action per state (first maximiser; 0 in goals and terminal states)
  double residual = 0.0;     ///< sup-norm of the last change ||V_k - V_{k-1}||
  double error_bound = 0.0;  ///< ||V_k - V*|| <= gamma/(1-gamma) * residual
  std::size_t iterations = 0;
};

/// Value iteration V_{k+1}(s) = max_{a in A^s} sum_s' T(s,a,s') (R(s') + R(s,a,s') + gamma
/// V_k(s')), V = 0 in goal and terminal states, until the bound gamma/(1-gamma) ||V_k - V_{k-1}||
/// <= tolerance. Throws rmdp::Error if max_iterations is reached first.
ValueIterationResult value_iteration(const model::TabularRmdp& model, double tolerance = 1e-12,
                                     std::size_t max_iterations = 1000000);

/// Sup-norm of the Bellman optimality residual max_s |max_a (R + gamma P V)(s, a) - V(s)|.
double bellman_optimality_residual(const model::TabularRmdp& model, std::span<const double> values);

}  // namespace rmdp::eval
