// A simulator written directly against rmdp::model::Environment (no TabularRmdp), learned with
// Sarsa(lambda) and checked against its known optimal policy. docs/embedding.md shows this file;
// CTest runs it as example.embedding.
//
//   rmdp_embedding_example [seed]
//
// Exit status 0 when the learned greedy policy is the optimal one, 1 otherwise, 2 on bad arguments.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/4_learning/learn/episode_record.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace {

using rmdp::ActionId;
using rmdp::StateId;
using rmdp::model::StepResult;

/// A windy chain walk. Cells 0..9 in a row, the goal at the right end (cell 9). "right" advances
/// one cell with probability 0.7, otherwise a gust pushes the agent one cell back (it stays in
/// cell 0); "left" moves one cell back and is not allowed in cell 0. Entering the goal pays +1 and
/// terminates the episode; after 100 steps the episode is truncated. Episodes start in a uniformly
/// random non-goal cell. For any gamma < 1 the optimal policy is "right" in every cell.
class WindyChain {
 public:
  static constexpr std::size_t cells = 10;
  static constexpr StateId goal = cells - 1;
  static constexpr ActionId left = 0;
  static constexpr ActionId right = 1;
  static constexpr double success = 0.7;
  static constexpr std::size_t horizon = 100;

  explicit WindyChain(std::uint64_t seed = 0) : rng_(seed) {}

  std::size_t num_states() const { return cells; }
  std::size_t num_actions() const { return 2; }

  /// A^s as a view of storage that outlives the call (the learner keeps the span for a step).
  std::span<const ActionId> allowed_actions(StateId s) const {
    if (s == goal) return {};                           // the episode has ended
    if (s == 0) return std::span(actions_).subspan(1);  // {right}
    return actions_;                                    // {left, right}
  }

  /// Reseeds this environment's own generator, then starts an episode.
  StateId reset(std::uint64_t seed) {
    rng_.seed(seed);
    return reset();
  }

  /// Starts an episode, continuing the current random stream: s_0 ~ b0 (uniform over cells 0..8).
  StateId reset() {
    state_ = static_cast<StateId>(rmdp::uniform_index(rng_, cells - 1));
    steps_ = 0;
    return state_;
  }

  StepResult step(ActionId a) {
    if (state_ == goal || a >= num_actions() || (a == left && state_ == 0))
      throw std::invalid_argument("WindyChain: action " + std::to_string(a) +
                                  " is not allowed in cell " + std::to_string(state_));
    if (a == left || rmdp::uniform_real(rng_) >= success)
      state_ = state_ > 0 ? state_ - 1 : 0;  // moved back, or pushed back by the wind
    else
      state_ = state_ + 1;
    ++steps_;
    StepResult result;
    result.state = state_;
    result.terminated = state_ == goal;             // a goal: no bootstrapping from s_{t+1}
    result.reward = result.terminated ? 1.0 : 0.0;  // r_t, paid on entering s_{t+1}
    // The time limit: the episode ends, but s_{t+1} is not terminal (learners bootstrap from it).
    result.truncated = !result.terminated && steps_ >= horizon;
    return result;
  }

 private:
  static constexpr std::array<ActionId, 2> actions_{left, right};
  rmdp::Rng rng_;
  StateId state_ = 0;
  std::size_t steps_ = 0;
};

static_assert(rmdp::model::Environment<WindyChain>);

/// One episode of Algorithm 1 written with SarsaLambda::update(): the same draws and updates as
/// SarsaLambda::run_episode, with room for your own bookkeeping (logging, an epsilon schedule, an
/// abstract learner observing the same experience as in Algorithm 3).
template <rmdp::model::Environment Env>
rmdp::learn::EpisodeRecord run_episode_stepwise(rmdp::learn::SarsaLambda& sarsa, Env& env,
                                                rmdp::Rng& rng) {
  rmdp::learn::EpisodeRecord record;
  double discount_power = 1.0;
  sarsa.begin_episode();                            // eta <- 0
  const auto behaviour = sarsa.behaviour_policy();  // epsilon-greedy over the current Q
  StateId s = env.reset();
  if (env.allowed_actions(s).empty()) return record;
  ActionId a = behaviour.sample(s, env.allowed_actions(s), rng);
  for (;;) {
    const StepResult step = env.step(a);
    ++record.steps;
    record.total_reward += step.reward;
    record.discounted_return += discount_power * step.reward;
    discount_power *= sarsa.parameters().discount;
    const auto next_allowed = env.allowed_actions(step.state);
    if (step.terminated || next_allowed.empty()) {  // Q(s', .) = 0: no a_{t+1} is needed
      sarsa.update(s, a, step.reward, step.state, 0, /*terminal=*/true);
      record.goal_reached = step.terminated && !step.not_goal;
      return record;
    }
    const ActionId next_action = behaviour.sample(step.state, next_allowed, rng);
    sarsa.update(s, a, step.reward, step.state, next_action, /*terminal=*/false);
    if (step.truncated) {  // the time limit ended the episode, but s' was not terminal: bootstrap
      record.truncated = true;
      return record;
    }
    s = step.state;
    a = next_action;
  }
}

bool parse_seed(const char* text, std::uint64_t& seed) {
  const char* end = text + std::strlen(text);
  const auto [stop, error] = std::from_chars(text, end, seed);
  return error == std::errc() && stop == end && stop != text;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  if (argc > 2 || (argc == 2 && !parse_seed(argv[1], seed))) {
    std::fprintf(stderr, "usage: %s [seed]\n", argv[0]);
    return 2;
  }
  constexpr std::size_t episodes = 2000;

  // One master seed, split into independent streams with derive_seed.
  WindyChain env(rmdp::derive_seed(seed, 0));
  rmdp::Rng rng(rmdp::derive_seed(seed, 1));
  rmdp::learn::SarsaLambda sarsa(env.num_states(), env.num_actions());  // the paper's parameters

  std::size_t goals = 0;
  for (std::size_t h = 0; h < episodes; ++h)
    goals += sarsa.run_episode(env, rng).goal_reached ? 1 : 0;

  // The same run written step by step with update() must learn exactly the same Q.
  WindyChain env2(rmdp::derive_seed(seed, 0));
  rmdp::Rng rng2(rmdp::derive_seed(seed, 1));
  rmdp::learn::SarsaLambda stepwise(env2.num_states(), env2.num_actions());
  for (std::size_t h = 0; h < episodes; ++h) run_episode_stepwise(stepwise, env2, rng2);
  const rmdp::learn::QFunction& learned = sarsa.q();
  const bool same =
      std::equal(learned.data(), learned.data() + learned.num_entries(), stepwise.q().data());

  std::printf(
      "windy chain, %zu cells; Sarsa(lambda), %zu episodes (%zu reached the goal), seed %llu\n",
      env.num_states(), episodes, goals, static_cast<unsigned long long>(seed));
  std::printf("cell   Q(left)  Q(right)  greedy\n");
  bool optimal = true;
  const rmdp::learn::QFunction& q = sarsa.q();
  for (StateId s = 0; s < WindyChain::goal; ++s) {
    // Optimal: "right" strictly better than the other allowed action, if any.
    const bool has_left = env.allowed_actions(s).size() == 2;
    const bool right_best = !has_left || q(s, WindyChain::right) > q(s, WindyChain::left);
    optimal &= right_best;
    char left_value[16] = "-";
    if (has_left) std::snprintf(left_value, sizeof left_value, "%.4f", q(s, WindyChain::left));
    std::printf("%4u %9s %9.4f  %s\n", s, left_value, q(s, WindyChain::right),
                right_best ? "right" : "left (not optimal)");
  }
  std::printf("step-wise update() loop: %s\n",
              same ? "same Q as run_episode" : "DIFFERENT Q from run_episode");
  std::printf("%s\n", optimal ? "OK: the greedy policy is optimal (right everywhere)"
                              : "FAIL: the greedy policy is not optimal");
  return optimal && same ? 0 : 1;
}
