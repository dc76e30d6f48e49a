#pragma once
// The per-step paths of EpsilonGreedyPolicy, inline because Sarsa(lambda) and S2L-RL draw every
// action through them. epsilon_greedy_policy.hpp includes this after its class; include that
// header, not this one.

#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"

namespace rmdp::learn {

inline bool EpsilonGreedyPolicy::explores(Rng& rng) const {
  // uniform_real(rng) < epsilon, compared on the integer draw: (x >> 11) * 2^-53 < epsilon.
  return (rng() >> 11) < explore_below_;
}

[[gnu::always_inline]] inline ActionId EpsilonGreedyPolicy::sample(
    StateId s, std::span<const ActionId> allowed, Rng& rng) const {
#if defined(__SSE2__)
  const bool explore = explores(rng);
  if (allowed.size() <= 4) [[likely]]
    return detail::sample_epsilon_greedy_few(greedy_.q().row(s), allowed, explore, rng);
  if (explore) return allowed[uniform_index(rng, allowed.size())];
#else
  if (explores(rng)) return allowed[uniform_index(rng, allowed.size())];
#endif
  return greedy_.sample(s, allowed, rng);
}

}  // namespace rmdp::learn
