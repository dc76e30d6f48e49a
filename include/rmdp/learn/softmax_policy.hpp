#pragma once

#include <span>

#include "rmdp/core/ids.hpp"
#include "rmdp/core/random.hpp"
#include "rmdp/learn/policy.hpp"
#include "rmdp/learn/q_function.hpp"

namespace rmdp::learn {

/// Boltzmann (softmax) action selection: pi(a | s) proportional to exp(Q(s, a) / temperature)
/// over A^s (the same rule Algorithm 4 applies to policies with tau = 1 / temperature).
///
/// Draws: one uniform_real, inverted through the cumulative distribution in the order of `allowed`.
class SoftmaxPolicy {
 public:
  /// Throws std::invalid_argument unless temperature > 0.
  SoftmaxPolicy(const QFunction& q, double temperature);

  core::ActionId sample(core::StateId s, std::span<const core::ActionId> allowed, Rng& rng) const;
  void distribution(core::StateId s, std::span<const core::ActionId> allowed,
                    std::span<double> out) const;

  double temperature() const { return temperature_; }
  void set_temperature(double temperature);

 private:
  const QFunction* q_;
  double temperature_;
};

static_assert(Policy<SoftmaxPolicy>);

}  // namespace rmdp::learn
