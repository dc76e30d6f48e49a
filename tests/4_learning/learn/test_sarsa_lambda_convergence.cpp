#include <catch2/catch.hpp>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

using namespace rmdp;

namespace {

double greedy_value(const model::TabularRmdp& model, const learn::SarsaLambda& sarsa) {
  const auto pi = eval::pair_distribution(model, learn::GreedyPolicy(sarsa.q()));
  return eval::initial_value(model, eval::evaluate_policy(model, pi));
}

}  // namespace

// With constant epsilon and mu, Sarsa(lambda) only hovers near the best epsilon-greedy policy; it
// converges to V* under GLIE exploration and decaying step sizes. The schedule below (both decay
// linearly over the run) and an optimistic Q_0 = 1 (the largest return) are what a user sets.
TEST_CASE("Sarsa(lambda) learns a greedy policy within 1% of V* on the gridworld", "[learning]") {
  const std::uint64_t seed = 20260;
  INFO("seed " << seed);
  gridworld::GridworldSpec spec;
  spec.map = std::string(gridworld::default_map());
  spec.moves = gridworld::compass_moves();
  const model::TabularRmdp model = gridworld::make_gridworld(spec);
  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);

  learn::SarsaLambdaParameters parameters;
  parameters.initial_q = 1.0;
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), parameters);
  model::TabularEnvironment env(model, derive_seed(seed, 0));
  Rng rng(derive_seed(seed, 1));
  const int episodes = 3000;
  for (int k = 0; k < episodes; ++k) {
    const double remaining = 1.0 - static_cast<double>(k) / episodes;
    sarsa.set_epsilon(0.2 * remaining);
    sarsa.set_learning_rate(0.05 * remaining + 0.001);
    sarsa.run_episode(env, rng);
  }
  const double v = greedy_value(model, sarsa);
  INFO("V^pi = " << v << ", V* = " << v_star);
  CHECK(v >= 0.99 * v_star);
  CHECK(v <= v_star + 1e-9);
}

TEST_CASE("with the paper's constant parameters the greedy value improves steadily", "[learning]") {
  const std::uint64_t seed = 7;
  INFO("seed " << seed);
  const model::TabularRmdp model = gridworld::make_default_gridworld();
  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions());
  model::TabularEnvironment env(model, derive_seed(seed, 0));
  Rng rng(derive_seed(seed, 1));
  const double before = greedy_value(model, sarsa);
  for (int k = 0; k < 1000; ++k) sarsa.run_episode(env, rng);
  const double after = greedy_value(model, sarsa);
  INFO("before " << before << ", after " << after << ", V* " << v_star);
  CHECK(after > before + 0.3 * v_star);
  CHECK(after <= v_star + 1e-9);
}
