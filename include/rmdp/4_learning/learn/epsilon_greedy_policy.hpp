#pragma once

#include <cstdint>
#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::learn {

/// The epsilon-greedy strategy of Algorithms 1-4: with probability epsilon a uniformly random
/// allowed action (the greedy one included), otherwise the greedy action.
///
/// Draws: one uniform_real u; if u < epsilon one uniform_index over `allowed`, else GreedyPolicy's.
class EpsilonGreedyPolicy {
 public:
  /// Throws std::invalid_argument unless 0 <= epsilon <= 1.
  EpsilonGreedyPolicy(const QFunction& q, double epsilon);

  ActionId sample(StateId s, std::span<const ActionId> allowed, Rng& rng) const;
  void distribution(StateId s, std::span<const ActionId> allowed, std::span<double> out) const;

  double epsilon() const { return epsilon_; }
  /// The exploration coin alone (one draw): true exactly when uniform_real(rng) < epsilon. What
  /// sample() flips first; S2L-RL flips it too before following any of its policies greedily.
  bool explores(Rng& rng) const;
  void set_epsilon(double epsilon);

 private:
  GreedyPolicy greedy_;
  double epsilon_;
  std::uint64_t explore_below_;  // ceil(epsilon * 2^53), exact
};

static_assert(Policy<EpsilonGreedyPolicy>);

}  // namespace rmdp::learn

#include "rmdp/4_learning/learn/detail/epsilon_greedy_policy.hpp"  // IWYU pragma: export
