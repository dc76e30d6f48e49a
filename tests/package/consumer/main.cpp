// Uses the installed rmdp headers and libraries: the default grid world, a few Sarsa(lambda)
// episodes over TabularEnvironment, and V* from value iteration. Prints one line starting with
// "consumer ok" and returns 0 when everything worked, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <iostream>

#include <rmdp/0_base/base/random.hpp>
#include <rmdp/1_model/model/tabular_environment.hpp>
#include <rmdp/1_model/model/tabular_rmdp.hpp>
#include <rmdp/2_front_end/gridworld/gridworld.hpp>
#include <rmdp/4_learning/eval/value_iteration.hpp>
#include <rmdp/4_learning/learn/sarsa_lambda.hpp>

int main() {
  try {
    const rmdp::model::TabularRmdp model = rmdp::gridworld::make_default_gridworld();

    rmdp::model::TabularEnvironment env(model, 7);
    rmdp::learn::SarsaLambda learner(model.num_states(), model.num_actions());
    rmdp::Rng rng(42);
    constexpr int episodes = 20;
    int goals = 0;
    std::size_t steps = 0;
    for (int e = 0; e < episodes; ++e) {
      const rmdp::learn::EpisodeRecord record = learner.run_episode(env, rng);
      goals += record.goal_reached ? 1 : 0;
      steps += record.steps;
    }
    const rmdp::learn::QFunction& q = learner.q();
    const double q_max = *std::max_element(q.data(), q.data() + q.num_entries());

    const rmdp::eval::ValueIterationResult vi = rmdp::eval::value_iteration(model, 1e-10);
    const double v_max = *std::max_element(vi.values.begin(), vi.values.end());

    const bool ok = steps > 0 && std::isfinite(q_max) && vi.values.size() == model.num_states() &&
                    v_max > 0.0 && v_max <= 1.0 && vi.error_bound <= 1e-10;
    std::cout << (ok ? "consumer ok" : "consumer FAILED") << " states=" << model.num_states()
              << " actions=" << model.num_actions() << " episodes=" << episodes
              << " goals=" << goals << " steps=" << steps << " max_q=" << q_max
              << " max_v*=" << v_max << " vi_iterations=" << vi.iterations << '\n';
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer failed: " << e.what() << '\n';
    return 1;
  }
}
