#pragma once
// What one learning episode of any agent did: the statistics every learner reports per episode.

#include <cstddef>
#include <cstdint>
#include <limits>

namespace rmdp::agents {

/// Which policy an episode followed (epsilon-greedily). Past policies are numbered from 0 in the
/// order they were given; `PolicyKind::past` carries that number in EpisodeStatistics::past_index.
enum class PolicyKind : std::uint8_t {
  concrete,  ///< pi_c: greedy in Q (Algorithm 1, and S2L-RL's W_0)
  abstract,  ///< pi_ab: greedy in Q_ab, grounded (Algorithm 2, and S2L-RL's W_1)
  past,      ///< a past abstract policy loaded from a file, grounded (S2L-RL's W_2..W_{np+1})
};

const char* to_string(PolicyKind kind);

/// One episode, as written to the tidy CSV of `rmdp learn` (one row per run x episode).
struct EpisodeStatistics {
  std::size_t episode = 0;  ///< 0-based
  PolicyKind policy = PolicyKind::concrete;
  std::size_t past_index = 0;  ///< which past policy, when policy == PolicyKind::past
  std::size_t steps = 0;       ///< actions applied
  double total_reward = 0.0;   ///< sum_t r_t
  /// sum_t gamma^t r_t, t from 0: the quantity S2L-RL's W averages (docs/algorithms.md).
  double discounted_return = 0.0;
  bool goal_reached = false;
  bool truncated = false;  ///< ended by the horizon H
  /// Groundings whose A_alpha ∩ A^s was empty, so a was drawn from A^s (Sections 3.2, 5.1).
  std::size_t grounding_fallbacks = 0;
  /// Groundings that succeeded (a drawn from A_alpha ∩ A^s).
  std::size_t groundings = 0;
  /// Greedy steps of a past policy in a sigma the policy file does not know: a uniformly random
  /// allowed action instead.
  std::size_t absent_fallbacks = 0;
  /// Exact V^pi (Equation 1) after this episode of the greedy concrete / greedy grounded abstract
  /// policy; NaN when not evaluated in this episode or when the agent has no such policy.
  double concrete_value = std::numeric_limits<double>::quiet_NaN();
  double abstract_value = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace rmdp::agents
