// S2L-RL environment steps per second against plain Sarsa(lambda), in the same run (target:
// S2L-RL at least 0.6x).
//
// Both run on the benchmark gridworld (the default 184-cell, 10-move gridworld of the foundation
// benchmark) with the paper's parameters and the same seeds; S2L-RL runs over the abstraction
// that abstracts the cells and keeps the moves ground (sigma = at(X) [∧ ...], alpha = move(d)), so
// every S2L-RL step also translates the experience, updates Q_ab when pi_c is followed, and
// grounds abstract actions when pi_ab is. Runs are interleaved (Sarsa, S2L-RL, Sarsa, ...); each
// side reports its median steps per second; the last line is the ratio S2L-RL / Sarsa.
//
// Smoke mode (for a CTest test): rmdp_s2l_bench --episodes 5 --runs 1

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace {

struct Timing {
  double seconds = 0.0;
  std::uint64_t steps = 0;
  double rate() const { return seconds > 0 ? static_cast<double>(steps) / seconds : 0.0; }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"S2L-RL steps per second against Sarsa(lambda) on the benchmark gridworld"};
  std::size_t episodes = 1000, runs = 11;
  std::uint64_t seed = 1;
  bool wall = false;
  std::string follow = "select", abstracted = "cells";
  app.add_option("--episodes", episodes, "Episodes per timed run")->check(CLI::PositiveNumber);
  app.add_option("--runs", runs, "Timed runs per side (interleaved)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Master seed");
  app.add_option("--follow", follow,
                 "select (Algorithm 4, default), concrete (pi_c in every episode: Sarsa(lambda) "
                 "observed by "
                 "passive abstraction) or abstract (pi_ab in every episode)")
      ->check(CLI::IsMember({"select", "concrete", "abstract"}));
  app.add_option("--abstraction", abstracted,
                 "cells (the cells abstracted, the moves ground: sigma = at(X), default) or "
                 "identity (nothing "
                 "abstracted: one sigma per cell)")
      ->check(CLI::IsMember({"cells", "identity"}));
  app.add_flag("--wall-clock", wall, "Time with the wall clock instead of the thread's CPU time");
  CLI11_PARSE(app, argc, argv);

  const rmdp::model::TabularRmdp model = rmdp::gridworld::make_default_gridworld();
  rmdp::abstraction::AbstractionSettings cells;
  cells.abstracted_types =
      abstracted == "identity" ? std::vector<std::string>{} : std::vector<std::string>{"cell"};
  const rmdp::abstraction::Abstraction abstraction(model, {}, cells);

  std::vector<double> sarsa_rates, s2l_rates;
  std::uint64_t s2l_abstract_episodes = 0, s2l_episodes = 0;
  for (std::size_t run = 0; run < runs; ++run) {
    const std::uint64_t env_seed = rmdp::derive_seed(seed, 2 * run),
                        agent_seed = rmdp::derive_seed(seed, 2 * run + 1);
    {
      rmdp::model::TabularEnvironment env(model, env_seed);
      rmdp::Rng rng(agent_seed);
      rmdp::learn::SarsaLambda learner(model.num_states(), model.num_actions());
      Timing t;
      const double start = rmdp::bench::now_seconds(wall);
      for (std::size_t e = 0; e < episodes; ++e) t.steps += learner.run_episode(env, rng).steps;
      t.seconds = rmdp::bench::now_seconds(wall) - start;
      sarsa_rates.push_back(t.rate());
    }
    {
      rmdp::model::TabularEnvironment env(model, env_seed);
      rmdp::Rng rng(agent_seed);
      rmdp::agents::S2lRl learner(abstraction, rmdp::agents::S2lParameters{});
      Timing t;
      const double start = rmdp::bench::now_seconds(wall);
      for (std::size_t e = 0; e < episodes; ++e) {
        const rmdp::agents::EpisodeStatistics statistics =
            follow == "select"
                ? learner.run_episode(env, rng)
                : learner.run_episode_following(env, follow == "concrete" ? 0 : 1, rng);
        t.steps += statistics.steps;
        s2l_abstract_episodes += statistics.policy != rmdp::agents::PolicyKind::concrete;
      }
      t.seconds = rmdp::bench::now_seconds(wall) - start;
      s2l_episodes += episodes;
      s2l_rates.push_back(t.rate());
    }
  }
  const double sarsa = median(sarsa_rates), s2l = median(s2l_rates);
  std::printf(
      "gridworld: %zu states, %zu actions; abstraction: %zu abstract states, %zu abstract "
      "actions\n",
      model.num_states(), model.num_actions(), abstraction.num_abstract_states(),
      abstraction.num_abstract_actions());
  std::printf("%zu runs x %zu episodes, %s clock, S2L-RL follows: %s\n", runs, episodes,
              wall ? "wall" : "thread CPU", follow.c_str());
  std::printf("Sarsa(lambda): %.2f Msteps/s (median)\n", sarsa / 1e6);
  std::printf(
      "S2L-RL:        %.2f Msteps/s (median), %.1f%% of its episodes followed pi_ab\n", s2l / 1e6,
      100.0 * static_cast<double>(s2l_abstract_episodes) / static_cast<double>(s2l_episodes));
  std::printf("ratio S2L-RL / Sarsa(lambda): %.2f\n", sarsa > 0 ? s2l / sarsa : 0.0);
  return 0;
}
