#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "rmdp/0_base/base/ids.hpp"

namespace rmdp::model {

/// Result of one environment step, in the Gymnasium convention.
struct StepResult {
  StateId state = 0;    ///< s_{t+1}
  double reward = 0.0;  ///< r_t, received on observing s_{t+1}
  bool terminated =
      false;  ///< s_{t+1} is a goal or terminal state: the episode ends, no bootstrapping
  bool truncated = false;  ///< the horizon H was reached: the episode ends, s_{t+1} is not terminal
  /// With terminated: s_{t+1} is a terminal state that is not a goal (a crash, fuel run out), so
  /// the episode ended without reaching the goal. An environment without such states leaves it
  /// false.
  bool not_goal = false;
};

/// What a tabular learner needs from an environment (Gymnasium's reset/step, plus the finite state
/// and action sets of an RMDP and the allowed actions A^s of Section 2).
///
/// `allowed_actions` returns a view into storage the environment owns (it must stay valid until the
/// next step or reset), so learners can keep it without copying.
/// `reset(seed)` reseeds the environment's own generator and starts an episode from b0; `reset()`
/// continues the current stream. A state with no allowed action ends the episode (goal and
/// terminal states expose none). Implemented by TabularEnvironment over a compiled TabularRmdp, and
/// by any simulator a user writes directly in C++ (see docs/embedding.md).
template <class E>
concept Environment = requires(E& env, const E& cenv, StateId s, ActionId a, std::uint64_t seed) {
  { cenv.num_states() } -> std::convertible_to<std::size_t>;
  { cenv.num_actions() } -> std::convertible_to<std::size_t>;
  { cenv.allowed_actions(s) } -> std::same_as<std::span<const ActionId>>;
  { env.reset(seed) } -> std::same_as<StateId>;
  { env.reset() } -> std::same_as<StateId>;
  { env.step(a) } -> std::same_as<StepResult>;
};

}  // namespace rmdp::model
