#pragma once

#include <span>

#include "rmdp/core/ids.hpp"
#include "rmdp/core/random.hpp"
#include "rmdp/learn/policy.hpp"
#include "rmdp/learn/q_function.hpp"

namespace rmdp::learn {

/// The greedy policy pi(s) = argmax_{a in A^s} Q(s, a) of Section 2, ties broken uniformly at random.
///
/// Draws: none when the maximum is unique; otherwise one uniform_index over the tied actions,
/// in the order of `allowed`.
class GreedyPolicy {
 public:
  explicit GreedyPolicy(const QFunction& q) : q_(&q) {}

  core::ActionId sample(core::StateId s, std::span<const core::ActionId> allowed, Rng& rng) const;
  /// Uniform over the maximising actions.
  void distribution(core::StateId s, std::span<const core::ActionId> allowed,
                    std::span<double> out) const;

  const QFunction& q() const { return *q_; }

 private:
  const QFunction* q_;
};

/// argmax over `allowed` of values[a], ties uniformly at random with the draw protocol above.
core::ActionId sample_argmax(const double* values, std::span<const core::ActionId> allowed, Rng& rng);

static_assert(Policy<GreedyPolicy>);

}  // namespace rmdp::learn
