#include <catch2/catch.hpp>

#include "models.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/4_learning/learn/q_matrix.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;

static_assert(model::Environment<AbstractEnvironment<model::TabularEnvironment>>);

TEST_CASE("the abstract environment maps reset and step to sigma and grounds alpha",
          "[environment]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  model::TabularEnvironment concrete(nav.model);
  AbstractEnvironment env(abs, concrete, 1);
  CHECK(env.num_states() == abs.num_abstract_states());
  CHECK(env.num_actions() == abs.num_abstract_actions());
  CHECK_THROWS_AS(env.step(0), std::invalid_argument);  // before reset
  std::size_t fallbacks = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const rmdp::StateId sigma = env.reset(seed);
    const rmdp::StateId s = env.ground_state();
    CHECK(sigma == abs.sigma_of(s));
    CHECK(s == concrete.state());
    const auto allowed = env.allowed_actions(sigma);
    REQUIRE_FALSE(allowed.empty());
    const auto expected = abs.abstract_actions(sigma);
    CHECK(std::equal(allowed.begin(), allowed.end(), expected.begin(), expected.end()));
    const rmdp::ActionId alpha = allowed.back();
    const model::StepResult r = env.step(alpha);
    const Grounding& g = env.last_grounding();
    if (g.fallback()) {
      ++fallbacks;
      CHECK(abs.allowed_ground_actions(s, alpha).empty());
    } else {
      CHECK(abs.alpha_of(g.action) == alpha);
    }
    CHECK(r.state == abs.sigma_of(env.ground_state()));
    CHECK(r.terminated == nav.model.is_goal(env.ground_state()));
  }
  // Both kinds of grounding were seen, so the checks of each branch ran.
  INFO("fallbacks " << fallbacks);
  CHECK(fallbacks > 0);
  CHECK(fallbacks < 40);
  CHECK(env.statistics().total() == 40);
  env.reset_statistics();
  CHECK(env.statistics().total() == 0);
  // No single step from those resets reaches the goal: walk an episode to its end, where sigma
  // allows nothing and a further step is refused.
  rmdp::StateId sigma = env.reset(7);
  model::StepResult last;
  for (std::size_t t = 0; t < 100000 && !last.terminated; ++t) {
    const auto allowed = env.allowed_actions(sigma);
    REQUIRE_FALSE(allowed.empty());
    last = env.step(allowed[t % allowed.size()]);
    sigma = last.truncated ? env.reset() : last.state;
  }
  REQUIRE(last.terminated);
  CHECK(nav.model.is_goal(env.ground_state()));
  CHECK(env.allowed_actions(last.state).empty());
  CHECK_THROWS_AS(env.step(0), std::invalid_argument);
}

TEST_CASE("Sarsa(lambda) runs unchanged over (sigma, alpha) and the fallbacks are counted",
          "[environment][sarsa]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  auto run = [&](AbstractActionSet mode, std::uint64_t seed) {
    model::TabularEnvironment concrete(nav.model);
    AbstractEnvironment env(abs, concrete, 0, mode);
    env.reset(seed);
    learn::SarsaLambda sarsa(env.num_states(), env.num_actions());
    Rng rng(seed);
    std::size_t goals = 0, steps = 0;
    for (int e = 0; e < 400; ++e) {
      const learn::EpisodeRecord rec = sarsa.run_episode(env, rng);
      goals += rec.goal_reached;
      steps += rec.steps;
    }
    return std::tuple{goals, steps, env.statistics(),
                      learn::QTable(learn::matrix(sarsa.q()))};  // a copy: the learner dies here
  };
  const auto [goals, steps, stats, q] = run(AbstractActionSet::sigma_members, 3);
  CHECK(goals == 400);  // every state of this task leads to the goal
  CHECK(stats.total() == steps);
  CHECK(stats.fallbacks >
        0);  // goToDoorAppGoal(X) chosen in state 9, where only goToEmptyAppGoal is allowed
  CHECK(stats.instantiated > stats.fallbacks);
  // Same seeds, same run.
  const auto [goals2, steps2, stats2, q2] = run(AbstractActionSet::sigma_members, 3);
  CHECK(steps2 == steps);
  CHECK(stats2.fallbacks == stats.fallbacks);
  CHECK(q2 == q);
  // Restricted to the current state's abstract actions, grounding never falls back.
  const auto [goals3, steps3, stats3, q3] = run(AbstractActionSet::current_state, 3);
  CHECK(goals3 == 400);
  CHECK(stats3.fallbacks == 0);
  CHECK(stats3.total() == steps3);
}

TEST_CASE("the adapter checks the wrapped environment's sizes", "[environment]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  const test::Navigation other;
  model::TabularRmdpBuilder b(other.bases.states, other.bases.actions);
  b.add_state(other.bases.state("nearGoal"), 1.0, true);
  b.set_initial({1.0});
  const model::TabularRmdp tiny = b.build();
  model::TabularEnvironment concrete(tiny);
  CHECK_THROWS_AS(AbstractEnvironment(abs, concrete), std::invalid_argument);
}
