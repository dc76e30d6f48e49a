#include <catch2/catch.hpp>
#include <vector>

#include "../support/small_models.hpp"
#include "rmdp/core/tabular_environment.hpp"

using namespace rmdp::core;

TEST_CASE("reset samples b0 and step samples T", "[environment]") {
  const std::uint64_t seed = 2024;
  INFO("seed " << seed);
  const TabularRmdp m = rmdp::test::make_chain(3, 0.3, 0.9);
  TabularEnvironment env(m, seed);
  CHECK(env.reset() == 0);
  int moved = 0;
  const int trials = 20000;
  for (int i = 0; i < trials; ++i) {
    env.reset();
    const StepResult r = env.step(0);
    moved += r.state == 1;
    CHECK_FALSE(r.terminated);
  }
  CHECK(static_cast<double>(moved) / trials == Approx(0.3).margin(0.015));
}

TEST_CASE("entering the goal terminates and pays R(goal)", "[environment]") {
  const TabularRmdp m = rmdp::test::make_chain(2, 1.0, 0.9);
  TabularEnvironment env(m, 1);
  env.reset();
  const StepResult r = env.step(0);
  CHECK(r.state == 1);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.reward == 1.0);
  CHECK(env.allowed_actions(1).empty());
  CHECK_THROWS_AS(env.step(0), std::invalid_argument);
}

TEST_CASE("the horizon truncates an episode", "[environment]") {
  rmdp::test::ChainVocabulary v(2);
  TabularRmdpBuilder b(v.states, v.actions);
  b.add_state(v.state(0));
  b.add_state(v.state(1), 1.0, true);
  b.add_action(0);
  b.add_action(1);
  b.add_transition(0, 0, 1, 1.0);
  b.add_transition(0, 1, 0, 1.0);
  b.set_initial({1.0, 0.0});
  b.set_horizon(3);
  const TabularRmdp m = b.build();
  TabularEnvironment env(m, 1);
  env.reset();
  CHECK_FALSE(env.step(1).truncated);
  CHECK_FALSE(env.step(1).truncated);
  const StepResult last = env.step(1);
  CHECK(last.truncated);
  CHECK_FALSE(last.terminated);
  CHECK(env.reset() == 0);
  CHECK(env.steps() == 0);
}

TEST_CASE("reset(seed) restarts the same stream", "[environment]") {
  const TabularRmdp m = rmdp::test::make_chain(5, 0.5, 0.9);
  TabularEnvironment a(m), b(m);
  a.reset(99);
  b.reset(99);
  for (int i = 0; i < 50; ++i) {
    const StepResult x = a.step(0), y = b.step(0);
    REQUIRE(x.state == y.state);
    if (x.terminated) {
      a.reset();
      b.reset();
    }
  }
}

TEST_CASE("an action outside A^s is refused", "[environment]") {
  const TabularRmdp m = rmdp::test::make_chain(3, 1.0, 0.9);
  TabularEnvironment env(m, 3);
  env.reset();
  CHECK_THROWS_WITH(env.step(7), "action 7 is not allowed in state 0");
}
