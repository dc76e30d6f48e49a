// The README quick start: Sarsa(lambda) (Algorithm 1, the paper's parameters) learns the shipped
// grid world; every k episodes the exact value V^pi of Equation (1) of the current greedy policy
// and of the epsilon-greedy behaviour policy is printed beside V* (value iteration). At the end the
// learned greedy policy is drawn on the map next to an optimal one.
//
//   rmdp_gridworld_example [--episodes 1000] [--seed 1] [--slip 0] [--eval-every 100]
//                          [--require-ratio X]
//
// Output is a deterministic function of the flags. Exit status: 0; 1 on an error; 2 when
// --require-ratio is given and V^pi / V* of the final greedy policy is below it; CLI11's codes for
// bad flags.

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <span>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace {

using rmdp::ActionId;
using rmdp::StateId;
using rmdp::model::TabularRmdp;

struct Options {
  std::size_t episodes = 1000;
  std::uint64_t seed = 1;
  double slip = 0.0;
  std::size_t eval_every = 100;
  double require_ratio = 0.0;
};

// One arrow per move of gridworld::ten_moves(), found by displacement (dx east, dy south).
std::string move_glyph(const rmdp::gridworld::Move& move) {
  struct Glyph {
    int dx, dy;
    const char* text;
  };
  static constexpr Glyph glyphs[] = {{0, -1, "↑"}, {1, -1, "↗"}, {1, 0, "→"},  {1, 1, "↘"},
                                     {0, 1, "↓"},  {-1, 1, "↙"}, {-1, 0, "←"}, {-1, -1, "↖"},
                                     {0, -2, "⇈"}, {0, 2, "⇊"}};
  for (const Glyph& g : glyphs)
    if (g.dx == move.dx && g.dy == move.dy) return g.text;
  return "?";
}

// The maximisers of values[a] over A^s (exact comparison, as GreedyPolicy does).
std::vector<ActionId> argmax(const double* values, std::span<const ActionId> allowed) {
  double best = values[allowed[0]];
  for (ActionId a : allowed) best = std::max(best, values[a]);
  std::vector<ActionId> out;
  for (ActionId a : allowed)
    if (values[a] == best) out.push_back(a);
  return out;
}

// Cell glyphs of a policy: the arrow of action[s], '·' where action[s] is empty (a tie), 'G' in the
// goal. The compiled grid world numbers its states like the free cells of the map (row by row).
std::vector<std::string> policy_glyphs(const TabularRmdp& model,
                                       const rmdp::gridworld::GridworldSpec& spec,
                                       const std::vector<std::vector<ActionId>>& action) {
  std::vector<std::string> glyphs(model.num_states());
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s))
      glyphs[s] = "G";
    else if (action[s].size() == 1)
      glyphs[s] = move_glyph(spec.moves[action[s].front()]);
    else
      glyphs[s] = "·";
  }
  return glyphs;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

int run(const Options& options) {
  // The shipped grid world, built from its spec so that render() can draw on the same map.
  const rmdp::gridworld::GridworldSpec spec = rmdp::gridworld::default_gridworld_spec(options.slip);
  const TabularRmdp model = rmdp::gridworld::make_gridworld(spec);

  const rmdp::eval::ValueIterationResult optimal = rmdp::eval::value_iteration(model);
  const double v_star = rmdp::eval::initial_value(model, optimal.values);

  rmdp::learn::SarsaLambdaParameters parameters;  // epsilon 0.2, mu 0.05, gamma 0.95, lambda 0.9
  parameters.discount = model.discount();         // learn the discount that V^pi is measured with
  rmdp::learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), parameters);
  // One master seed: stream 0 drives the environment (b0, T), stream 1 the learner's choices.
  rmdp::model::TabularEnvironment env(model, rmdp::derive_seed(options.seed, 0));
  rmdp::Rng rng(rmdp::derive_seed(options.seed, 1));

  auto value_of = [&](const auto& policy) {
    const auto values =
        rmdp::eval::evaluate_policy(model, rmdp::eval::pair_distribution(model, policy));
    return rmdp::eval::initial_value(model, values);
  };

  std::printf("grid world: %zu states, %zu moves, slip %g, gamma %g, H %zu\n", model.num_states(),
              model.num_actions(), spec.slip, model.discount(), model.horizon());
  std::printf(
      "Sarsa(lambda): epsilon %g, mu %g, gamma %g, lambda %g, trace cut-off %g; seed %llu\n",
      parameters.epsilon, parameters.learning_rate, parameters.discount, parameters.trace_decay,
      parameters.trace_cutoff, static_cast<unsigned long long>(options.seed));
  std::printf("V* = %.6f (value iteration, %zu sweeps)\n\n", v_star, optimal.iterations);
  std::printf(" episode  steps/ep  goal%%   V(greedy)  V(ε-greedy)         V*  greedy/V*\n");

  double ratio = 0.0;
  std::size_t block_steps = 0, block_goals = 0, block_episodes = 0;
  auto report = [&](std::size_t episode) {
    const double greedy = value_of(rmdp::learn::GreedyPolicy(sarsa.q()));
    ratio = greedy / v_star;
    const double behaviour = value_of(sarsa.behaviour_policy());
    if (block_episodes == 0)
      std::printf("%8zu %9s %6s", episode, "-", "-");
    else
      std::printf("%8zu %9.1f %5.0f%%", episode,
                  static_cast<double>(block_steps) / static_cast<double>(block_episodes),
                  100.0 * static_cast<double>(block_goals) / static_cast<double>(block_episodes));
    std::printf(" %11.6f %12.6f %10.6f %10.4f\n", greedy, behaviour, v_star, ratio);
    block_steps = block_goals = block_episodes = 0;
  };

  report(0);
  for (std::size_t episode = 1; episode <= options.episodes; ++episode) {
    const rmdp::learn::EpisodeRecord record = sarsa.run_episode(env, rng);
    block_steps += record.steps;
    block_goals += record.goal_reached ? 1 : 0;
    ++block_episodes;
    if (episode % options.eval_every == 0 || episode == options.episodes) report(episode);
  }

  // The maps: learned greedy policy (ties, i.e. untouched states, as '·') and an optimal policy.
  std::vector<std::vector<ActionId>> learned(model.num_states()), best(model.num_states());
  std::size_t optimal_states = 0, decision_states = 0;
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    const auto allowed = model.allowed_actions(s);
    learned[s] = argmax(sarsa.q().row(s), allowed);
    best[s] = {optimal.policy[s]};
    // Is every greedy action optimal, i.e. Q*(s, a) = V*(s) up to the value iteration error?
    ++decision_states;
    bool all_optimal = true;
    for (ActionId a : learned[s]) {
      const std::size_t pair = model.pair_index(s, a);
      all_optimal &= optimal.pair_values[pair] >= optimal.values[s] - 1e-9;
    }
    optimal_states += all_optimal ? 1 : 0;
  }
  const auto left = lines_of(rmdp::gridworld::render(spec, policy_glyphs(model, spec, learned)));
  const auto right = lines_of(rmdp::gridworld::render(spec, policy_glyphs(model, spec, best)));
  std::printf("\n%-24s%s\n", "learned greedy policy", "an optimal policy (value iteration)");
  for (std::size_t i = 0; i < left.size(); ++i)
    std::printf("%s    %s\n", left[i].c_str(), right[i].c_str());
  std::printf("(↑ ↗ → ↘ ↓ ↙ ← ↖ moves, ⇈ ⇊ jumps of two cells, · tie, G goal)\n");
  std::printf("\ngreedy action optimal in %zu of %zu states; V^pi/V* = %.4f after %zu episodes\n",
              optimal_states, decision_states, ratio, options.episodes);

  if (options.require_ratio > 0.0 && !(ratio >= options.require_ratio)) {
    std::fprintf(stderr, "error: V^pi/V* = %.4f is below --require-ratio %g\n", ratio,
                 options.require_ratio);
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Sarsa(lambda) on the shipped grid world, with the exact value of its policies beside V*."};
  Options options;
  // Range also rejects negative counts, which CLI11 2.1 would otherwise wrap around to huge values.
  app.add_option("--episodes", options.episodes, "learning episodes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{0}, std::size_t{100'000'000}));
  app.add_option("--seed", options.seed, "master seed (environment and learner streams)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) {
            std::uint64_t value = 0;
            const auto [end, error] =
                std::from_chars(text.data(), text.data() + text.size(), value);
            return error == std::errc() && end == text.data() + text.size()
                       ? std::string()
                       : "Value " + text + " is not an integer in [0, 2^64)";
          },
          "64-BIT"));
  app.add_option("--slip", options.slip, "probability that a move fails and the agent stays")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) {
            std::istringstream in(text);
            double p = -1.0;
            in >> p;
            return in && in.eof() && p >= 0.0 && p < 1.0 ? std::string()
                                                         : "Value " + text + " not in [0, 1)";
          },
          "in [0, 1)"));
  app.add_option("--eval-every", options.eval_every, "evaluate the policies every k episodes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000'000}));
  app.add_option("--require-ratio", options.require_ratio,
                 "exit with status 2 if the final V^pi/V* is below this value")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);

  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
