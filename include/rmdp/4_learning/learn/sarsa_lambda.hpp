#pragma once

#include <cstddef>
#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/prefetch.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/4_learning/learn/eligibility_traces.hpp"
#include "rmdp/4_learning/learn/episode_record.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::learn {

/// Parameters of Sarsa(lambda); the defaults are the paper's (Section 5.2).
struct SarsaLambdaParameters {
  double learning_rate = 0.05;  ///< mu
  double discount = 0.95;       ///< gamma
  double trace_decay = 0.9;     ///< lambda
  double epsilon = 0.2;         ///< exploration of the epsilon-greedy behaviour policy
  /// Traces below this value are dropped (0 = exact). At most 1e-4; see ReplacingTraces.
  double trace_cutoff = 1e-4;
  /// Q_0(s, a) for every pair (the paper: 0). An optimistic value (e.g. the largest possible
  /// return) makes the greedy part explore untried actions systematically.
  double initial_q = 0.0;
};

/// Throws rmdp::SettingsError naming the first parameter out of range, in declaration order
/// (`SarsaLambdaParameters::learning_rate must be in [0, 1], got 1.5`): learning_rate, epsilon
/// and trace_decay in [0, 1], discount in [0, 1), trace_cutoff in [0, 1e-4], initial_q finite.
void validate(const SarsaLambdaParameters& parameters);

/// Sarsa(lambda) exactly as Algorithm 1: replacing traces reset every episode, epsilon-greedy
/// behaviour over A^s with ties broken uniformly, on-policy TD error
/// delta_t = r_t + gamma Q(s_{t+1}, a_{t+1}) - Q(s_t, a_t) (without the bootstrap term when
/// s_{t+1} is terminal), Q <- Q + mu delta eta.
///
/// Runs over any model::Environment: a compiled RMDP, a C++ simulator, or an abstraction adapter
/// over (sigma, alpha) (Algorithm 2). update() is the step-wise entry point used by passive
/// abstraction (Algorithm 3) and S2L-RL (Algorithm 4).
class SarsaLambda {
 public:
  static constexpr double max_trace_cutoff = 1e-4;

  /// Throws rmdp::SettingsError on a parameter out of range, as validate() does.
  SarsaLambda(std::size_t num_states, std::size_t num_actions,
              const SarsaLambdaParameters& parameters = {});

  const QFunction& q() const { return q_; }
  /// Writable Q (an initial value function, say). Do not store -0.0 in it unless Q_0 is -0.0:
  /// update() relies on no entry being -0.0 to skip steps whose mu * delta is 0.
  QFunction& q() { return q_; }
  const SarsaLambdaParameters& parameters() const { return parameters_; }
  const ReplacingTraces& traces() const { return traces_; }

  // Each setter changes one parameter; a value out of its range (validate()'s) is the calling
  // program's mistake: std::invalid_argument naming the parameter.

  /// mu in [0, 1].
  void set_learning_rate(double mu);
  /// gamma in [0, 1); rebuilds the traces (call between episodes).
  void set_discount(double gamma);
  /// lambda in [0, 1]; rebuilds the traces.
  void set_trace_decay(double lambda);
  /// epsilon in [0, 1].
  void set_epsilon(double epsilon);
  /// cut-off in [0, 1e-4]; rebuilds the traces.
  void set_trace_cutoff(double cutoff);

  /// (Re)initialises eta with 0.
  void begin_episode() { traces_.clear(); }
  /// One step of Algorithm 1 on the experience <s, a, r, s', a'>; `terminal` means s' ends the
  /// episode in a goal (Q(s', .) is taken as 0 and a' is ignored). Returns delta_t.
  [[gnu::always_inline]] double update(StateId s, ActionId a, double reward, StateId next,
                                       ActionId next_action, bool terminal) {
    const double target = terminal ? reward : reward + parameters_.discount * q_(next, next_action);
    const double delta = target - q_(s, a);
    const double scale = parameters_.learning_rate * delta;
    traces_.visit(q_.index(s, a));
    // A zero step (mu * delta = 0, as on every step before a reward is first seen) adds +-0 to
    // every traced entry, which changes no entry but a -0.0 (to +0.0): skip the walk. No entry is
    // ever -0.0 (x + y is -0.0 only if both are) unless Q_0 is, and then it is not skipped.
    if (scale != 0.0 || !skip_zero_steps_) traces_.add_to(q_.data(), scale);
    return delta;
  }

  /// The epsilon-greedy behaviour policy over the current Q.
  EpsilonGreedyPolicy behaviour_policy() const { return {q_, parameters_.epsilon}; }

  /// Runs one whole episode of Algorithm 1 in `env`, drawing actions from `rng`.
  /// The episode ends on a goal (terminated), on truncation (the last update bootstraps on the
  /// chosen a_{t+1}, since s_{t+1} is not terminal), or in a state without allowed actions.
  template <model::Environment Env>
  EpisodeRecord run_episode(Env& env, Rng& rng);
  /// The same episode over a compiled model, with the same draws, the same Q and the same record
  /// as the template's, the environment's step written into the loop (TabularEnvironment's
  /// draw_outcome) and, on a table too large for the caches, the next state's model rows fetched
  /// while its action is chosen.
  EpisodeRecord run_episode(model::TabularEnvironment& env, Rng& rng);

 private:
  void rebuild_traces();
  /// Starts loading what the next step reads of state s (Q(s, .) for the action choice, the trace
  /// times of (s, .) for the visit) while the environment's own loads for s are under way: on a
  /// large table these are cache misses, and without a hint they would wait for one another.
  void prefetch(StateId s) const {
    const double* row = q_.row(s);
    prefetch_line(row);
    prefetch_line(row + q_.num_actions() - 1);
    traces_.prefetch(q_.index(s, 0), q_.num_actions());
  }

  SarsaLambdaParameters parameters_;
  QFunction q_;
  ReplacingTraces traces_;
  bool skip_zero_steps_;  // Q_0 is not -0.0 (see update)
};

template <model::Environment Env>
EpisodeRecord SarsaLambda::run_episode(Env& env, Rng& rng) {
  begin_episode();
  const EpsilonGreedyPolicy behaviour = behaviour_policy();
  EpisodeRecord record;
  StateId s = env.reset();
  std::span<const ActionId> allowed = env.allowed_actions(s);
  if (allowed.empty()) {
    record.goal_reached = true;
    return record;
  }
  ActionId a = behaviour.sample(s, allowed, rng);
  double discount_power = 1.0;
  for (;;) {
    const model::StepResult step = env.step(a);
    prefetch(step.state);
    ++record.steps;
    record.total_reward += step.reward;
    record.discounted_return += discount_power * step.reward;
    discount_power *= parameters_.discount;
    const std::span<const ActionId> next_allowed = env.allowed_actions(step.state);
    if (step.terminated || next_allowed.empty()) {
      update(s, a, step.reward, step.state, 0, true);
      record.goal_reached = step.terminated && !step.not_goal;
      return record;
    }
    const ActionId next_action = behaviour.sample(step.state, next_allowed, rng);
    update(s, a, step.reward, step.state, next_action, false);
    if (step.truncated) {
      record.truncated = true;
      return record;
    }
    s = step.state;
    a = next_action;
  }
}

}  // namespace rmdp::learn
