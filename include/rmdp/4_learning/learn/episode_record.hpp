#pragma once

#include <cstddef>

namespace rmdp::learn {

/// What one learning episode did: the per-episode statistics of Sections 3.3 and 5.2.
struct EpisodeRecord {
  std::size_t steps = 0;           ///< actions applied
  double total_reward = 0.0;       ///< sum_h r_h
  double discounted_return = 0.0;  ///< sum_h gamma^h r_h (the quantity W averages, Section 4)
  bool goal_reached = false;       ///< ended by entering a goal state (terminated, not not_goal)
  bool truncated = false;          ///< ended by the horizon H
};

}  // namespace rmdp::learn
