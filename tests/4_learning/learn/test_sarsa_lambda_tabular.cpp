#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "support/small_models.hpp"

using namespace rmdp;

namespace {

// A random model: `states` states, of which the last is a goal (R = 1) and the one before it a
// terminal state that is not a goal (R = -1); every other state allows 1 to 4 of `actions` ground
// actions spread over their range, each with 1 to 7 outcomes (random probabilities, a random
// transition reward on some). b0 is uniform over the other states.
model::TabularRmdp make_random_model(std::size_t states, std::size_t actions, std::uint64_t seed) {
  auto vocabulary = std::make_shared<model::Vocabulary>();
  const TypeId cell = vocabulary->add_type("cell");
  const TypeId move = vocabulary->add_type("move");
  for (std::size_t i = 0; i < states; ++i) vocabulary->add_constant("c" + std::to_string(i), cell);
  for (std::size_t k = 0; k < actions; ++k) vocabulary->add_constant("m" + std::to_string(k), move);
  const PredicateId at = vocabulary->add_predicate("at", model::PredicateKind::state, {cell});
  const PredicateId go = vocabulary->add_predicate("go", model::PredicateKind::action, {move});
  auto state_atoms = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state);
  auto action_atoms =
      std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action);
  model::TabularRmdpBuilder b(state_atoms, action_atoms);
  const StateId goal = static_cast<StateId>(states - 1), crash = goal - 1;
  for (std::size_t i = 0; i < states; ++i)
    b.add_state(model::StateDescription{state_atoms->id({at, {static_cast<ConstantId>(i)}})},
                i == goal    ? 1.0
                : i == crash ? -1.0
                             : 0.0,
                i == goal, i == crash);
  for (std::size_t k = 0; k < actions; ++k)
    b.add_action(action_atoms->id({go, {static_cast<ConstantId>(states + k)}}));
  Rng rng(seed);
  for (StateId s = 0; s < crash; ++s) {
    const std::size_t allowed = 1 + uniform_index(rng, 4);
    for (std::size_t j = 0; j < allowed; ++j) {
      const auto a =
          static_cast<ActionId>((j * actions) / allowed + uniform_index(rng, actions / allowed));
      const std::size_t outcomes = 1 + uniform_index(rng, 7);
      std::vector<double> weight(outcomes);
      double total = 0.0;
      for (double& w : weight) total += (w = 0.1 + uniform_real(rng));
      const double reward = uniform_index(rng, 3) == 0 ? uniform_real(rng) - 0.5 : 0.0;
      for (std::size_t o = 0; o < outcomes; ++o)
        b.add_transition(s, a, static_cast<StateId>(uniform_index(rng, states)), weight[o] / total,
                         reward);
    }
  }
  std::vector<StateId> start(crash);
  for (StateId s = 0; s < crash; ++s) start[s] = s;
  b.set_initial_uniform(start);
  return b.build();
}

bool same_bits(const learn::QFunction& x, const learn::QFunction& y) {
  return x.num_entries() == y.num_entries() &&
         std::memcmp(x.data(), y.data(), x.num_entries() * sizeof(double)) == 0;
}

// The overload over a TabularEnvironment against the generic template on the same streams: the
// same records, trajectories, generators and Q, bit for bit, episode after episode.
void compare_with_template(const model::TabularRmdp& model, std::uint64_t seed, int episodes,
                           std::size_t horizon = 0) {
  INFO("seed " << seed << ", " << model.num_states() << " states, " << model.num_actions()
               << " actions");
  learn::SarsaLambda fused(model.num_states(), model.num_actions());
  learn::SarsaLambda generic(model.num_states(), model.num_actions());
  model::TabularEnvironment env_a(model, seed), env_b(model, seed);
  if (horizon != 0) {
    env_a.set_horizon(horizon);
    env_b.set_horizon(horizon);
  }
  Rng rng_a(derive_seed(seed, 1)), rng_b(derive_seed(seed, 1));
  std::size_t goals = 0, ends = 0, truncations = 0, steps = 0;
  for (int episode = 0; episode < episodes; ++episode) {
    INFO("episode " << episode);
    const learn::EpisodeRecord x = fused.run_episode(env_a, rng_a);
    const learn::EpisodeRecord y = generic.run_episode<model::TabularEnvironment>(env_b, rng_b);
    REQUIRE(x.steps == y.steps);
    REQUIRE(x.goal_reached == y.goal_reached);
    REQUIRE(x.truncated == y.truncated);
    REQUIRE(std::memcmp(&x.total_reward, &y.total_reward, sizeof(double)) == 0);
    REQUIRE(std::memcmp(&x.discounted_return, &y.discounted_return, sizeof(double)) == 0);
    REQUIRE(env_a.state() == env_b.state());
    REQUIRE(env_a.steps() == env_b.steps());
    REQUIRE(rng_a == rng_b);
    goals += x.goal_reached;
    truncations += x.truncated;
    ends += !x.goal_reached && !x.truncated;
    steps += x.steps;
  }
  REQUIRE(same_bits(fused.q(), generic.q()));
  // The run went through the endings the model has, so the comparison covered them.
  CHECK(steps > static_cast<std::size_t>(episodes));
  CHECK(goals + ends > 0);
  if (horizon != 0) CHECK(truncations > 0);
}

}  // namespace

TEST_CASE("run_episode over a TabularEnvironment equals the generic episode, bit for bit",
          "[sarsa][tabular]") {
  SECTION("a random model: 1 to 7 outcomes, transition rewards, a terminal state, truncation") {
    const model::TabularRmdp m = make_random_model(60, 12, 5);
    compare_with_template(m, 21, 300);
    compare_with_template(m, 22, 300, 6);
  }
  SECTION("the default gridworld with slip (two outcomes), and the cliff walk") {
    compare_with_template(gridworld::make_default_gridworld(0.2), 31, 150);
    compare_with_template(test::make_cliff(0.8, 0.9), 32, 200);
  }
  SECTION("a table past the fetch-ahead size (2^16 entries), with the dense (s, a) cells") {
    const model::TabularRmdp m = make_random_model(6000, 12, 7);
    REQUIRE(m.num_states() * m.num_actions() >= (std::size_t{1} << 16));
    compare_with_template(m, 41, 60);
  }
  SECTION("a model without the dense (s, a) cells (more than 2^22 of them)") {
    const model::TabularRmdp m = make_random_model(2200, 2000, 6);
    REQUIRE(m.num_states() * m.num_actions() > (std::size_t{1} << 22));
    compare_with_template(m, 51, 60);
  }
}
