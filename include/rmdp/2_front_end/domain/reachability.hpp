#pragma once

#include <cstddef>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::domain {

/// Which states of a compiled task can still reach a goal (the state graph of T, walked backwards
/// from G with Boost.Graph's breadth-first search). A non-goal state that cannot is a dead end: no
/// policy ever collects the goal reward from it.
struct ReachabilityReport {
  std::size_t states = 0;
  std::size_t goal_states = 0;
  /// Terminal states that are not goals: the episode ends there, and no goal is reachable from
  /// them (they are among the dead ends).
  std::size_t terminal_states = 0;
  std::size_t edges = 0;           ///< distinct (s, s') with T(s, a, s') > 0 for some a
  std::size_t reach_goal = 0;      ///< states (goals included) from which a goal is reachable
  std::vector<StateId> dead_ends;  ///< non-goal states from which no goal is reachable
  std::size_t initial_states = 0;  ///< states with b0(s) > 0
  /// Of those, the states from which a goal is reachable: 0 (with initial_states > 0) means no
  /// episode can ever reach a goal.
  std::size_t initial_reach_goal = 0;
};

ReachabilityReport analyse_reachability(const model::TabularRmdp& model);

}  // namespace rmdp::domain
