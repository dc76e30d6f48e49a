#pragma once

#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/policy.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::learn {

/// Boltzmann (softmax) action selection: pi(a | s) proportional to exp(Q(s, a) / temperature)
/// over A^s (the same rule Algorithm 4 applies to policies with tau = 1 / temperature).
///
/// Draws: one uniform_real, inverted through the cumulative distribution in the order of `allowed`.
class SoftmaxPolicy {
 public:
  /// Throws std::invalid_argument unless temperature > 0.
  SoftmaxPolicy(const QFunction& q, double temperature);

  ActionId sample(StateId s, std::span<const ActionId> allowed, Rng& rng) const;
  void distribution(StateId s, std::span<const ActionId> allowed, std::span<double> out) const;

  double temperature() const { return temperature_; }
  void set_temperature(double temperature);

 private:
  const QFunction* q_;
  double temperature_;
};

static_assert(Policy<SoftmaxPolicy>);

}  // namespace rmdp::learn
