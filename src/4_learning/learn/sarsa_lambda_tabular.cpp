// SarsaLambda::run_episode over a compiled model: the generic episode of sarsa_lambda.hpp with the
// environment's step written into the loop.

#include <cstddef>
#include <span>

#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::learn {
namespace {

/// Tables of at least this many (s, a) entries (Q of 512 KiB, the size of a core's L2 cache on the
/// machines measured) miss the cache: their rows are fetched ahead. Smaller ones stay cached, where
/// the fetches would only cost instructions.
constexpr std::size_t fetch_ahead_entries = std::size_t{1} << 16;

}  // namespace

EpisodeRecord SarsaLambda::run_episode(model::TabularEnvironment& env, Rng& rng) {
  const model::TabularRmdp& model = env.model();
  begin_episode();
  const EpsilonGreedyPolicy behaviour = behaviour_policy();
  EpisodeRecord record;
  StateId s = env.reset();
  const std::span<const ActionId> allowed = env.allowed_actions(s);
  if (allowed.empty()) {
    record.goal_reached = true;
    return record;
  }
  const bool fetch_ahead = q_.num_entries() >= fetch_ahead_entries;
  const std::size_t horizon = env.horizon();
  std::size_t steps = env.steps();
  ActionId a = behaviour.sample(s, allowed, rng);
  double discount_power = 1.0;
  for (;;) {
    // env.step(a): the outcome, then what entering it means (terminated, truncated, goal).
    const model::Outcome& outcome = env.draw_outcome(s, a);
    const StateId next = outcome.state;
    const double reward = outcome.reward;
    ++steps;
    if (fetch_ahead) {
      model.prefetch_steps(next);
      prefetch(next);
    }
    ++record.steps;
    record.total_reward += reward;
    record.discounted_return += discount_power * reward;
    discount_power *= parameters_.discount;
    const bool terminated = model.is_terminal(next);
    const std::span<const ActionId> next_allowed =
        terminated ? std::span<const ActionId>{} : model.allowed_actions(next);
    if (terminated || next_allowed.empty()) {
      update(s, a, reward, next, 0, true);
      record.goal_reached = terminated && model.is_goal(next);
      env.set_position(next, steps);
      return record;
    }
    const ActionId next_action = behaviour.sample(next, next_allowed, rng);
    update(s, a, reward, next, next_action, false);
    if (steps >= horizon) {
      record.truncated = true;
      env.set_position(next, steps);
      return record;
    }
    s = next;
    a = next_action;
  }
}

}  // namespace rmdp::learn
