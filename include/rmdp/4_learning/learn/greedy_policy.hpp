#pragma once

#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/policy.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::learn {

/// The greedy policy pi(s) = argmax_{a in A^s} Q(s, a) of Section 2, ties broken uniformly at
/// random.
///
/// Draws: none when the maximum is unique; otherwise one uniform_index over the tied actions,
/// in the order of `allowed`.
class GreedyPolicy {
 public:
  explicit GreedyPolicy(const QFunction& q) : q_(&q) {}

  ActionId sample(StateId s, std::span<const ActionId> allowed, Rng& rng) const;
  /// Uniform over the maximising actions.
  void distribution(StateId s, std::span<const ActionId> allowed, std::span<double> out) const;

  const QFunction& q() const { return *q_; }

 private:
  const QFunction* q_;
};

/// argmax over a in `allowed` of values[a], ties broken uniformly at random with GreedyPolicy's
/// draws: exactly what scanning `allowed` in order returns and draws, where an
/// action replaces the best so far only when its value is greater (so a NaN at allowed[0] makes
/// allowed[0] the answer, and a NaN elsewhere is never chosen) and the tie break is one
/// uniform_index over the maximising actions in the order of `allowed`. `allowed` is not empty.
/// Inline and without data-dependent branches before the (rare) tie break: the action choice of
/// every learning step.
[[gnu::always_inline]] inline ActionId sample_argmax(const double* values,
                                                     std::span<const ActionId> allowed, Rng& rng);

static_assert(Policy<GreedyPolicy>);

}  // namespace rmdp::learn

#include "rmdp/4_learning/learn/detail/greedy_policy.hpp"  // IWYU pragma: export
