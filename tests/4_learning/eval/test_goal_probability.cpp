#include <catch2/catch.hpp>
#include <vector>

#include "rmdp/4_learning/eval/goal_probability.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "support/small_models.hpp"

using namespace rmdp;

namespace {

// States s0 (start), s1, d (a dead end: only `stay`, a self-loop), g (goal). In s0, `right` is
// the risky route: g with 0.9, d with 0.1; `stay` is the detour to s1. In s1, `right` reaches g
// with 0.6, d with 0.2 and returns to s0 with 0.2. By hand: P*(s0) = max(0.9, P*(s1)) and
// P*(s1) = 0.6 + 0.2 P*(s0); the detour alone would give x = 0.6 + 0.2 x = 0.75 < 0.9, so
// P*(s0) = 0.9 and P*(s1) = 0.6 + 0.2 * 0.9 = 0.78.
model::TabularRmdp two_routes(double gamma, std::vector<double> b0) {
  test::ChainVocabulary v(4);
  model::TabularRmdpBuilder b(v.states, v.actions);
  const StateId s0 = b.add_state(v.state(0));
  const StateId s1 = b.add_state(v.state(1));
  const StateId d = b.add_state(v.state(2));
  const StateId g = b.add_state(v.state(3), 1.0, true);
  const ActionId right = b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  const ActionId stay = b.add_action(v.actions->id({*v.vocabulary->find_predicate("stay"), {}}));
  b.add_transition(s0, right, g, 0.9);
  b.add_transition(s0, right, d, 0.1);
  b.add_transition(s0, stay, s1, 1.0);
  b.add_transition(s1, right, g, 0.6);
  b.add_transition(s1, right, d, 0.2);
  b.add_transition(s1, right, s0, 0.2);
  b.add_transition(d, stay, d, 1.0);
  b.set_initial(std::move(b0));
  b.set_discount(gamma);
  return b.build();
}

}  // namespace

TEST_CASE("MAXPROB of the two routes takes the likelier one, by hand", "[goal-probability]") {
  const model::TabularRmdp m = two_routes(0.95, {1.0, 0.0, 0.0, 0.0});
  const eval::GoalProbabilityResult r = eval::max_goal_probability(m);
  REQUIRE(r.probabilities.size() == 4);
  CHECK(r.probabilities[0] == Approx(0.9).margin(1e-12));
  CHECK(r.probabilities[1] == Approx(0.78).margin(1e-12));
  CHECK(r.probabilities[2] == 0.0);  // the dead end
  CHECK(r.probabilities[3] == 1.0);  // the goal
  CHECK(r.from_initial == Approx(0.9).margin(1e-12));
  CHECK(r.last_change <= 1e-12);
  // Every iterate is a lower bound: nothing above the true value.
  CHECK(r.probabilities[0] <= 0.9 + 1e-15);
}

TEST_CASE("MAXPROB ignores the discount and the rewards, and weighs b0", "[goal-probability]") {
  // A small discount changes V*, not the probabilities.
  const model::TabularRmdp m = two_routes(0.1, {0.5, 0.25, 0.25, 0.0});
  const eval::GoalProbabilityResult r = eval::max_goal_probability(m);
  CHECK(r.probabilities[0] == Approx(0.9).margin(1e-12));
  CHECK(r.probabilities[1] == Approx(0.78).margin(1e-12));
  CHECK(r.from_initial == Approx(0.5 * 0.9 + 0.25 * 0.78 + 0.25 * 0.0).margin(1e-12));
}

TEST_CASE("MAXPROB of a chain whose every state can reach the goal is 1", "[goal-probability]") {
  // Moving right succeeds with 0.3 and stays otherwise: the goal is reached with probability 1,
  // approached geometrically (P_k(s3) = 1 - 0.7^k for the state next to the goal).
  const model::TabularRmdp chain = test::make_chain(4, 0.3, 0.9);
  const eval::GoalProbabilityResult r = eval::max_goal_probability(chain, 1e-13);
  for (double p : r.probabilities) CHECK(p == Approx(1.0).margin(1e-10));
  CHECK(r.from_initial == Approx(1.0).margin(1e-10));
  CHECK(r.iterations > 10);
}

TEST_CASE("MAXPROB stops with an error when the iterations run out", "[goal-probability]") {
  const model::TabularRmdp chain = test::make_chain(4, 0.3, 0.9);
  CHECK_THROWS_WITH(eval::max_goal_probability(chain, 1e-13, 3),
                    Catch::Contains("did not reach the tolerance in 3 iterations"));
}

TEST_CASE("MAXPROB is 0 in a terminal state that is not a goal", "[goal-probability]") {
  // s0: `right` reaches the goal g with 0.3 and the terminal crash state c with 0.7; `stay`
  // stays. The crash ends the episode: P*(c) = 0, and retrying is impossible, so P*(s0) = 0.3.
  test::ChainVocabulary v(3);
  model::TabularRmdpBuilder b(v.states, v.actions);
  const StateId s0 = b.add_state(v.state(0));
  const StateId c = b.add_state(v.state(1), 0.0, false, /*terminal=*/true);
  const StateId g = b.add_state(v.state(2), 1.0, true);
  const ActionId right = b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  const ActionId stay = b.add_action(v.actions->id({*v.vocabulary->find_predicate("stay"), {}}));
  b.add_transition(s0, right, g, 0.3);
  b.add_transition(s0, right, c, 0.7);
  b.add_transition(s0, stay, s0, 1.0);
  b.set_initial({1.0, 0.0, 0.0});
  const model::TabularRmdp m = b.build();
  REQUIRE(m.is_terminal(c));
  const eval::GoalProbabilityResult r = eval::max_goal_probability(m);
  CHECK(r.probabilities[c] == 0.0);
  CHECK(r.probabilities[g] == 1.0);
  CHECK(r.probabilities[s0] == Approx(0.3).margin(1e-12));
  CHECK(r.from_initial == Approx(0.3).margin(1e-12));
}
