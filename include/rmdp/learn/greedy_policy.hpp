#pragma once

#include <algorithm>
#include <cstddef>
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
/// Inline and branch-free up to the (rare) tie break: the maximum by maxsd, then the number of
/// tied actions and the first of them. Same result and draws as a compare-and-branch scan.
inline core::ActionId sample_argmax(const double* values, std::span<const core::ActionId> allowed, Rng& rng) {
  const core::ActionId* a = allowed.data();
  const std::size_t n = allowed.size();
  double best = values[a[0]];
  for (std::size_t i = 1; i < n; ++i) best = std::max(best, values[a[i]]);
  std::size_t ties = 0, first = 0;
  for (std::size_t i = n; i-- > 0;) {
    const bool tie = values[a[i]] == best;
    ties += tie;
    first = tie ? i : first;
  }
  if (ties <= 1) return a[first];  // ties == 0 only if values[a[0]] is NaN: a[0], as a scan would
  std::size_t pick = uniform_index(rng, ties);
  for (std::size_t i = first;; ++i)
    if (values[a[i]] == best && pick-- == 0) return a[i];
}

inline core::ActionId GreedyPolicy::sample(core::StateId s, std::span<const core::ActionId> allowed,
                                           Rng& rng) const {
  return sample_argmax(q_->row(s), allowed, rng);
}

static_assert(Policy<GreedyPolicy>);

}  // namespace rmdp::learn
