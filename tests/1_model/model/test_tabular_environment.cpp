#include <algorithm>
#include <catch2/catch.hpp>
#include <memory>
#include <string>
#include <vector>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "support/small_models.hpp"

using namespace rmdp;
using namespace rmdp::model;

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

TEST_CASE("entering a terminal state terminates without reaching the goal", "[environment]") {
  const TabularRmdp m = rmdp::test::make_cliff(0.0, 0.9);  // right always falls
  TabularEnvironment env(m, 1);
  env.reset();
  const StepResult r = env.step(0);
  CHECK(r.state == 3);
  CHECK(r.terminated);
  CHECK(r.not_goal);
  CHECK_FALSE(r.truncated);
  CHECK(r.reward == -1.0);
  CHECK(env.allowed_actions(3).empty());
  CHECK_THROWS_AS(env.step(0), std::invalid_argument);
  // Entering the goal: terminated, not not_goal.
  const TabularRmdp safe = rmdp::test::make_cliff(1.0, 0.9);
  TabularEnvironment walk(safe, 1);
  walk.reset();
  CHECK_FALSE(walk.step(0).terminated);
  const StepResult last = walk.step(0);
  CHECK(last.terminated);
  CHECK_FALSE(last.not_goal);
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

namespace {

// The states visited from `start` by 200 steps of `right`, restarting (reset()) at the goal.
std::vector<StateId> walk_from(TabularEnvironment& env, StateId start) {
  std::vector<StateId> states{start};
  for (int i = 0; i < 200; ++i) {
    const StepResult r = env.step(0);
    states.push_back(r.state);
    if (r.terminated) states.push_back(env.reset());
  }
  return states;
}

}  // namespace

TEST_CASE("reset(seed) restarts the same stream", "[environment]") {
  const TabularRmdp m = rmdp::test::make_chain(5, 0.5, 0.9);
  // Different construction seeds and a different history before the reset: only the seed counts.
  TabularEnvironment a(m, 1), b(m, 2);
  b.reset();
  b.step(0);
  const std::vector<StateId> first = walk_from(a, a.reset(99));
  CHECK(walk_from(b, b.reset(99)) == first);
  CHECK(walk_from(a, a.reset(99)) == first);  // again, after the stream has been used
  // It is the stream of an environment constructed with seed 99.
  TabularEnvironment fresh(m, 99);
  CHECK(walk_from(fresh, fresh.reset()) == first);
  // Another seed gives another stream: 200 fair coin flips agree by chance with odds 2^-200.
  CHECK(walk_from(b, b.reset(100)) != first);
}

TEST_CASE("an action outside A^s is refused", "[environment]") {
  const TabularRmdp m = rmdp::test::make_chain(3, 1.0, 0.9);
  TabularEnvironment env(m, 3);
  env.reset();
  CHECK_THROWS_WITH(env.step(7), "action 7 is not allowed in state 0");
}

namespace {

// A ring of `cells` cells plus a goal cell; move(d_i) is allowed in cell i only if i < cells and
// moves on w.p. 0.7 (stays w.p. 0.3); move(d_{i+1}) is a deterministic jump back to cell 0; the
// goal keeps a self-loop (stored in A^s, hidden by the environment). With cells * (cells + 1) above
// 2^22 the model has no dense (s, a) tables, so the environment takes the searching path.
TabularRmdp make_ring(std::size_t cells, std::vector<double> b0 = {}) {
  auto vocabulary = std::make_shared<Vocabulary>();
  const TypeId cell = vocabulary->add_type("cell");
  const TypeId direction = vocabulary->add_type("direction");
  for (std::size_t i = 0; i <= cells; ++i) vocabulary->add_constant("c" + std::to_string(i), cell);
  for (std::size_t i = 0; i < cells; ++i)
    vocabulary->add_constant("d" + std::to_string(i), direction);
  const PredicateId at = vocabulary->add_predicate("at", PredicateKind::state, {cell});
  const PredicateId move = vocabulary->add_predicate("move", PredicateKind::action, {direction});
  auto states = std::make_shared<HerbrandBase>(vocabulary, PredicateKind::state);
  auto actions = std::make_shared<HerbrandBase>(vocabulary, PredicateKind::action);
  TabularRmdpBuilder b(states, actions);
  for (std::size_t i = 0; i <= cells; ++i)
    b.add_state(StateDescription{states->id({at, {static_cast<ConstantId>(i)}})},
                i == cells ? 1.0 : 0.0, i == cells);
  for (std::size_t i = 0; i < cells; ++i)
    b.add_action(actions->id({move, {static_cast<ConstantId>(cells + 1 + i)}}));
  for (std::size_t i = 0; i < cells; ++i) {
    const auto s = static_cast<StateId>(i);
    b.add_transition(s, static_cast<ActionId>(i), s + 1, 0.7);
    b.add_transition(s, static_cast<ActionId>(i), s, 0.3);
    if (i + 1 < cells) b.add_transition(s, static_cast<ActionId>(i + 1), 0, 1.0);
  }
  b.add_transition(static_cast<StateId>(cells), 0, static_cast<StateId>(cells), 1.0);
  if (b0.empty()) {
    b0.assign(cells + 1, 0.0);
    b0[0] = 1.0;
  }
  b.set_initial(b0);
  return b.build();
}

// step_outcomes(s, a) against its definition, for every (s, a) and a few actions out of range.
void check_step_outcomes(const TabularRmdp& m) {
  for (StateId s = 0; s < m.num_states(); ++s)
    for (ActionId a = 0; a < m.num_actions() + 2; ++a) {
      const auto got = m.step_outcomes(s, a);
      const std::size_t pair = m.pair_index(s, a);
      if (pair == m.num_pairs() || m.is_goal(s)) {
        if (!got.empty())
          FAIL("state " << s << ", action " << a << ": outcomes where none are allowed");
        continue;
      }
      const auto expected = m.outcomes(pair);
      if (got.data() != expected.data() || got.size() != expected.size())
        FAIL("state " << s << ", action " << a << ": not the pair's outcomes");
    }
}

// One walk of the environment; every step must be one of the pair's outcomes with its reward.
void check_walk(const TabularRmdp& m, std::uint64_t seed) {
  INFO("seed " << seed);
  TabularEnvironment env(m, seed);
  StateId s = env.reset();
  for (int t = 0; t < 2000; ++t) {
    const auto allowed = env.allowed_actions(s);
    if (allowed.empty()) {
      CHECK_THROWS_AS(env.step(0), std::invalid_argument);
      s = env.reset();
      continue;
    }
    const ActionId a = allowed[static_cast<std::size_t>(t) % allowed.size()];
    const StepResult r = env.step(a);
    const auto outcomes = m.outcomes(m.pair_index(s, a));
    const auto hit = std::find_if(outcomes.begin(), outcomes.end(),
                                  [&](const Outcome& o) { return o.state == r.state; });
    REQUIRE(hit != outcomes.end());
    CHECK(r.reward == hit->reward);
    CHECK(r.terminated == m.is_goal(r.state));
    s = r.state;
  }
}

}  // namespace

TEST_CASE("step_outcomes and steps agree with pair_index, with and without the dense tables",
          "[environment]") {
  const TabularRmdp small = make_ring(9);
  check_step_outcomes(small);
  check_walk(small, 11);
  const TabularRmdp large = make_ring(2048);  // 2049 x 2048 (s, a) cells > 2^22: no dense tables
  CHECK(large.num_states() * large.num_actions() > (std::size_t{1} << 22));
  check_step_outcomes(large);
  check_walk(large, 12);
  TabularEnvironment env(large, 1);
  env.reset();
  CHECK_THROWS_WITH(env.step(5), "action 5 is not allowed in state 0");
}

TEST_CASE(
    "prefetch_steps takes every state, with and without the dense tables, and changes nothing",
    "[environment]") {
  // Every state, the goal with its stored self-loop and the last state among them; a state
  // without any pair is make_fan's goals (below). The walks repeat after the hints.
  const TabularRmdp small = make_ring(9), large = make_ring(2048);
  for (const TabularRmdp* m : {&small, &large}) {
    for (StateId s = 0; s < m->num_states(); ++s) m->prefetch_steps(s);
    check_step_outcomes(*m);
  }
  check_walk(small, 11);
  check_walk(large, 12);
}

namespace {

// A fan: from state 0, action k - 1 (k = 1..n) has k outcomes, to states 1..k with probabilities
// proportional to 1, 2, ..., k; states 1..n are goals paying R = i. b0 = state 0.
TabularRmdp make_fan(std::size_t n) {
  auto vocabulary = std::make_shared<Vocabulary>();
  const TypeId cell = vocabulary->add_type("cell");
  const TypeId arm = vocabulary->add_type("arm");
  for (std::size_t i = 0; i <= n; ++i) vocabulary->add_constant("c" + std::to_string(i), cell);
  for (std::size_t k = 1; k <= n; ++k) vocabulary->add_constant("k" + std::to_string(k), arm);
  const PredicateId at = vocabulary->add_predicate("at", PredicateKind::state, {cell});
  const PredicateId pull = vocabulary->add_predicate("pull", PredicateKind::action, {arm});
  auto states = std::make_shared<HerbrandBase>(vocabulary, PredicateKind::state);
  auto actions = std::make_shared<HerbrandBase>(vocabulary, PredicateKind::action);
  TabularRmdpBuilder b(states, actions);
  for (std::size_t i = 0; i <= n; ++i)
    b.add_state(StateDescription{states->id({at, {static_cast<ConstantId>(i)}})},
                static_cast<double>(i), i > 0);
  for (std::size_t k = 1; k <= n; ++k) {
    b.add_action(actions->id({pull, {static_cast<ConstantId>(n + k)}}));
    const double total = static_cast<double>(k * (k + 1) / 2);
    for (std::size_t i = 1; i <= k; ++i)
      b.add_transition(0, static_cast<ActionId>(k - 1), static_cast<StateId>(i),
                       static_cast<double>(i) / total);
  }
  std::vector<double> b0(n + 1, 0.0);
  b0[0] = 1.0;
  b.set_initial(b0);
  return b.build();
}

}  // namespace

TEST_CASE("draw_outcome draws the outcome step() enters, with the same draws", "[environment]") {
  // One to six outcomes: the single one (no draw), the branch-free two to four, the walk beyond.
  const std::size_t n = 6;
  const TabularRmdp m = make_fan(n);
  for (ActionId a = 0; a < n; ++a) {
    INFO("action " << a << " (" << a + 1 << " outcomes)");
    TabularEnvironment stepped(m, 7 + a), drawn(m, 7 + a);
    std::vector<int> seen(n + 1, 0);
    for (int t = 0; t < 400; ++t) {
      REQUIRE(stepped.reset() == drawn.reset());
      const StepResult r = stepped.step(a);
      const Outcome& o = drawn.draw_outcome(drawn.state(), a);
      REQUIRE(o.state == r.state);
      CHECK(o.reward == r.reward);
      drawn.set_position(o.state, drawn.steps() + 1);
      REQUIRE(drawn.state() == stepped.state());
      REQUIRE(drawn.steps() == stepped.steps());
      ++seen[o.state];
    }
    // Every outcome occurred (the least likely has probability 2 / (k (k + 1)) >= 1/21).
    for (std::size_t i = 1; i <= a + 1; ++i) CHECK(seen[i] > 0);
  }
  for (StateId s = 0; s < m.num_states(); ++s) m.prefetch_steps(s);  // goals without any pair
  TabularEnvironment env(m, 1);
  env.reset();
  CHECK_THROWS_WITH(env.draw_outcome(0, 7), "action 7 is not allowed in state 0");
  CHECK_THROWS_WITH(env.draw_outcome(1, 0), "action 0 is not allowed in state 1");  // a goal
}

TEST_CASE("reset draws the state std::upper_bound finds in b0's CDF", "[environment]") {
  // Rings of 1 to 60 cells with a random b0 (a third of the cells at 0, the goal too) against the
  // definition: u = uniform_real * CDF total, the first state whose CDF exceeds u.
  rmdp::Rng data(20261218);
  std::size_t resets = 0;
  for (std::size_t cells = 1; cells <= 60; ++cells) {
    std::vector<double> b0(cells + 1, 0.0);
    double total = 0.0;
    for (std::size_t i = 0; i < cells; ++i)
      if (i == 0 || rmdp::uniform_index(data, 3) != 0) total += b0[i] = uniform_real(data) + 0.01;
    for (double& p : b0) p /= total;
    const TabularRmdp m = make_ring(cells, b0);
    std::vector<double> cdf(b0.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < b0.size(); ++i) cdf[i] = (sum += b0[i]);
    const std::uint64_t seed = data();
    TabularEnvironment env(m, seed);
    rmdp::Rng draws(seed);
    for (int t = 0; t < 300; ++t) {
      const double u = uniform_real(draws) * cdf.back();
      const auto expected =
          static_cast<StateId>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
      INFO(cells << " cells, reset " << t);
      REQUIRE(env.reset() == expected);
      REQUIRE(b0[expected] > 0.0);
      ++resets;
    }
  }
  CHECK(resets == 18000);
}
