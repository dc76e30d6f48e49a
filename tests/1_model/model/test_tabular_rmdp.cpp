#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "support/small_models.hpp"

using namespace rmdp;
using namespace rmdp::model;
using Catch::Matchers::Contains;
using rmdp::test::ChainVocabulary;

TEST_CASE("a compiled chain exposes states, actions, A^s and CSR transitions", "[tabular]") {
  const TabularRmdp m = rmdp::test::make_chain(4, 0.8, 0.9);
  CHECK(m.num_states() == 4);
  CHECK(m.num_actions() == 2);
  CHECK(m.num_pairs() == 6);
  CHECK(m.allowed_actions(3).empty());
  REQUIRE(m.allowed_actions(0).size() == 2);
  CHECK(m.state_name(2) == "at(s2)");
  CHECK(m.action_name(0) == "right");
  const auto out = m.outcomes(m.pair_index(0, 0));
  REQUIRE(out.size() == 2);
  CHECK(out[0].state == 0);
  CHECK(out[0].probability == Approx(0.2));
  CHECK(out[1].state == 1);
  CHECK(out[1].reward == 0.0);
  CHECK(m.outcomes(m.pair_index(2, 0))[1].reward == 1.0);  // R(s') paid on entering the goal
  CHECK(m.pair_index(3, 0) == m.num_pairs());
  CHECK(m.is_goal(3));
  CHECK(m.discount() == 0.9);
}

TEST_CASE("the builder merges repeated outcomes", "[tabular]") {
  ChainVocabulary v(2);
  TabularRmdpBuilder b(v.states, v.actions);
  b.add_state(v.state(0));
  b.add_state(v.state(1), 1.0, true);
  b.add_action(0);
  b.add_transition(0, 0, 1, 0.25);
  b.add_transition(0, 0, 0, 0.5);
  b.add_transition(0, 0, 1, 0.25);
  b.set_initial({1.0, 0.0});
  const TabularRmdp m = b.build();
  REQUIRE(m.outcomes(0).size() == 2);
  CHECK(m.outcomes(0)[1].probability == 0.5);
  CHECK_FALSE(m.has_transition_rewards());
}

TEST_CASE("R(s, a, s') adds to R(s')", "[tabular]") {
  ChainVocabulary v(2);
  TabularRmdpBuilder b(v.states, v.actions);
  b.add_state(v.state(0));
  b.add_state(v.state(1), 1.0, true);
  b.add_action(0);
  b.add_transition(0, 0, 1, 1.0, -0.25);
  b.set_initial({1.0, 0.0});
  const TabularRmdp m = b.build();
  CHECK(m.has_transition_rewards());
  CHECK(m.outcomes(0)[0].reward == 0.75);
}

namespace {

// A valid two-state model as plain data, to break one field at a time.
TabularRmdpData valid_data() {
  ChainVocabulary v(2);
  TabularRmdpData d;
  d.state_atoms = v.states;
  d.action_atoms = v.actions;
  d.state_descriptions = {v.state(0), v.state(1)};
  d.action_descriptions = {0, 1};
  d.pair_offset = {0, 2, 2};
  d.pair_action = {0, 1};
  d.outcome_offset = {0, 2, 3};
  d.outcome_state = {0, 1, 0};
  d.outcome_probability = {0.5, 0.5, 1.0};
  d.state_reward = {0.0, 1.0};
  d.goal = {false, true};
  d.initial = {1.0, 0.0};
  return d;
}

}  // namespace

TEST_CASE("the valid data builds a model that holds exactly that data", "[tabular]") {
  TabularRmdpData d = valid_data();
  d.discount = 0.8;
  d.horizon = 7;
  const TabularRmdp m(d);
  CHECK(m.num_states() == 2);
  CHECK(m.num_actions() == 2);
  CHECK(m.num_pairs() == 2);
  CHECK(m.num_transitions() == 3);
  CHECK(m.state_name(1) == "at(s1)");
  CHECK(m.action_name(1) == "stay");
  REQUIRE(m.allowed_actions(0).size() == 2);
  CHECK(m.allowed_actions(0)[1] == 1);
  CHECK(m.allowed_actions(1).empty());
  const auto right = m.outcomes(m.pair_index(0, 0));
  REQUIRE(right.size() == 2);
  CHECK(right[0].state == 0);
  CHECK(right[0].probability == 0.5);
  CHECK(right[0].reward == 0.0);
  CHECK(right[1].state == 1);
  CHECK(right[1].reward == 1.0);  // R(s') of the goal
  const auto stay = m.outcomes(m.pair_index(0, 1));
  REQUIRE(stay.size() == 1);
  CHECK(stay[0].state == 0);
  CHECK(stay[0].probability == 1.0);
  CHECK_FALSE(m.is_goal(0));
  CHECK(m.is_goal(1));
  CHECK(m.initial_distribution()[0] == 1.0);
  CHECK(m.initial_distribution()[1] == 0.0);
  CHECK(m.discount() == 0.8);
  CHECK(m.horizon() == 7);
  // Without terminal states: is_terminal is is_goal.
  CHECK_FALSE(m.has_terminal_states());
  CHECK_FALSE(m.is_terminal(0));
  CHECK(m.is_terminal(1));
}

namespace {

void check_same_data(const TabularRmdpData& a, const TabularRmdpData& b) {
  CHECK(a.state_atoms == b.state_atoms);
  CHECK(a.action_atoms == b.action_atoms);
  CHECK(a.state_descriptions == b.state_descriptions);
  CHECK(a.action_descriptions == b.action_descriptions);
  CHECK(a.pair_offset == b.pair_offset);
  CHECK(a.pair_action == b.pair_action);
  CHECK(a.outcome_offset == b.outcome_offset);
  CHECK(a.outcome_state == b.outcome_state);
  CHECK(a.outcome_probability == b.outcome_probability);
  REQUIRE(a.outcome_reward.size() == b.outcome_reward.size());
  for (std::size_t k = 0; k < a.outcome_reward.size(); ++k)  // bit for bit, -0.0 included
    CHECK(std::bit_cast<std::uint64_t>(a.outcome_reward[k]) ==
          std::bit_cast<std::uint64_t>(b.outcome_reward[k]));
  CHECK(a.state_reward == b.state_reward);
  CHECK(a.goal == b.goal);
  CHECK(a.terminal == b.terminal);
  CHECK(a.initial == b.initial);
  CHECK(a.discount == b.discount);
  CHECK(a.horizon == b.horizon);
}

}  // namespace

TEST_CASE("data() gives back exactly the data the model was made from", "[tabular]") {
  TabularRmdpData d = valid_data();
  check_same_data(TabularRmdp(d).data(), d);
  // R(s, a, s') that R(s') + R(s, a, s') - R(s') recovers exactly (the model then keeps only the
  // sums), and values it does not: 0.1 + 0.2 - 0.1 != 0.2 in doubles, and -0.0.
  d.outcome_reward = {-1.0, 20.0, -0.5};
  check_same_data(TabularRmdp(d).data(), d);
  d.state_reward = {0.1, 1.0};
  d.outcome_reward = {0.2, 0.0, -1.0};
  const TabularRmdp inexact(d);
  CHECK(inexact.outcomes(0)[0].reward == 0.1 + 0.2);
  check_same_data(inexact.data(), d);
  d.state_reward = {0.0, 1.0};
  d.outcome_reward = {-0.0, 0.0, 0.0};
  check_same_data(TabularRmdp(d).data(), d);
  d.terminal = {false, true};
  check_same_data(TabularRmdp(d).data(), d);
}

TEST_CASE("a model's memory_bytes counts its arrays and grows with its transitions", "[tabular]") {
  const TabularRmdp small = rmdp::test::make_chain(3, 0.5, 0.9);
  const TabularRmdp large = rmdp::test::make_chain(300, 0.5, 0.9);
  CHECK(small.memory_bytes() > sizeof(TabularRmdp));
  // Per transition at least its Outcome, per state at least its description.
  CHECK(large.memory_bytes() - small.memory_bytes() >=
        (large.num_transitions() - small.num_transitions()) * sizeof(rmdp::model::Outcome) +
            297 * sizeof(rmdp::model::StateDescription));
}

TEST_CASE("the dense (s, a) cells give the pairs and steps A^s and the outcomes say", "[tabular]") {
  // Small models have the cells; a terminal state keeps its pairs but steps nowhere.
  const TabularRmdp cliff = rmdp::test::make_cliff(0.9, 0.9);
  const TabularRmdp chain = rmdp::test::make_chain(30, 0.5, 0.9);
  for (const TabularRmdp* m : {&cliff, &chain}) {
    for (rmdp::StateId s = 0; s < m->num_states(); ++s)
      for (rmdp::ActionId a = 0; a <= m->num_actions(); ++a) {
        const auto allowed = m->allowed_actions(s);
        const auto it = std::find(allowed.begin(), allowed.end(), a);
        const std::size_t want =
            it == allowed.end() ? m->num_pairs() : m->pair_begin(s) + (it - allowed.begin());
        CHECK(m->pair_index(s, a) == want);
        const auto step = m->step_outcomes(s, a);
        if (want == m->num_pairs() || m->is_terminal(s)) {
          CHECK(step.empty());
        } else {
          CHECK(step.data() == m->outcomes(want).data());
          CHECK(step.size() == m->outcomes(want).size());
        }
      }
  }
}

TEST_CASE("the builder stores terminal flags only when some state is terminal", "[tabular]") {
  CHECK(rmdp::test::make_chain(3, 0.5, 0.9).data().terminal.empty());
  const TabularRmdp cliff = rmdp::test::make_cliff(0.9, 0.9);
  CHECK(cliff.data().terminal == std::vector<bool>{false, false, false, true});
  CHECK(cliff.is_terminal(2));  // the goal
  CHECK(cliff.is_goal(2));
  CHECK(cliff.is_terminal(3));
  CHECK_FALSE(cliff.is_goal(3));
}

TEST_CASE("validation names the state, the action and the numbers", "[tabular]") {
  SECTION("a row that does not sum to 1") {
    auto d = valid_data();
    d.outcome_probability[1] = 0.4;
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("state 0 (at(s0)), action 0 (right)") &&
                                          Contains("sum to 0.9") && Contains("expected 1"));
  }
  SECTION("a probability outside [0, 1]") {
    auto d = valid_data();
    d.outcome_probability = {-0.5, 1.5, 1.0};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("T(s, a, s') = -0.5") && Contains("not in [0, 1]"));
  }
  SECTION("a goal state that is not absorbing") {
    auto d = valid_data();
    d.pair_offset = {0, 2, 3};
    d.pair_action = {0, 1, 0};
    d.outcome_offset = {0, 2, 3, 4};
    d.outcome_state = {0, 1, 0, 0};
    d.outcome_probability = {0.5, 0.5, 1.0, 1.0};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("state 1 (at(s1)), action 0 (right)") &&
                                          Contains("goal state must be absorbing"));
  }
  SECTION("a goal state with a self-loop is fine") {
    auto d = valid_data();
    d.pair_offset = {0, 2, 3};
    d.pair_action = {0, 1, 0};
    d.outcome_offset = {0, 2, 3, 4};
    d.outcome_state = {0, 1, 0, 1};
    d.outcome_probability = {0.5, 0.5, 1.0, 1.0};
    const TabularRmdp m(d);
    CHECK(m.is_goal(1));
    REQUIRE(m.pair_index(1, 0) == 2);
    const auto loop = m.outcomes(2);
    REQUIRE(loop.size() == 1);
    CHECK(loop[0].state == 1);
    CHECK(loop[0].probability == 1.0);
  }
  SECTION("a non-goal state without actions") {
    auto d = valid_data();
    d.goal = {false, false};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      Contains("state 1 (at(s1)) is not a goal state and has no allowed action"));
  }
  SECTION("a terminal state without actions is fine, and ends the episode") {
    auto d = valid_data();
    d.goal = {false, false};
    d.terminal = {false, true};
    const TabularRmdp m(d);
    CHECK_FALSE(m.is_goal(1));
    CHECK(m.is_terminal(1));
    CHECK_FALSE(m.is_terminal(0));
    CHECK(m.has_terminal_states());
  }
  SECTION("a terminal state that is not absorbing") {
    auto d = valid_data();
    d.goal = {false, false};
    d.terminal = {false, true};
    d.pair_offset = {0, 2, 3};
    d.pair_action = {0, 1, 0};
    d.outcome_offset = {0, 2, 3, 4};
    d.outcome_state = {0, 1, 0, 0};
    d.outcome_probability = {0.5, 0.5, 1.0, 1.0};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("state 1 (at(s1)), action 0 (right)") &&
                                          Contains("terminal state must be absorbing"));
    d.outcome_state = {0, 1, 0, 1};  // a self-loop
    const TabularRmdp m(d);
    CHECK(m.is_terminal(1));
    CHECK(m.step_outcomes(1, 0).empty());  // the episode has ended there
  }
  SECTION("terminal flags for some of the states") {
    auto d = valid_data();
    d.terminal = {true};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("terminal has 1 entries, expected 2"));
  }
  SECTION("b0 that is not a distribution") {
    auto d = valid_data();
    d.initial = {0.5, 0.25};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("b0 sums to 0.75"));
    d.initial = {1.5, -0.5};
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("b0(0) = 1.5 is not in [0, 1]"));
  }
  SECTION("gamma outside [0, 1)") {
    auto d = valid_data();
    d.discount = 1.0;
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("discount gamma = 1 is not in [0, 1)"));
  }
  SECTION("an unknown next state") {
    auto d = valid_data();
    d.outcome_state[1] = 7;
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("leads to state id 7"));
  }
  SECTION("an unknown action") {
    auto d = valid_data();
    d.pair_action[1] = 5;
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("allows action id 5"));
  }
  SECTION("two states with one description") {
    auto d = valid_data();
    d.state_descriptions[1] = d.state_descriptions[0];
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("states 0 and 1 have the same description at(s0)"));
  }
  SECTION("the first state that repeats an earlier description is named, with that state") {
    auto d = rmdp::test::make_chain(5, 0.5, 0.9).data();
    d.state_descriptions[3] = d.state_descriptions[1];  // the first repeat, of state 1
    d.state_descriptions[4] = d.state_descriptions[0];  // sorts first, repeats later
    CHECK_THROWS_WITH(TabularRmdp(d), Contains("states 1 and 3 have the same description at(s1)"));
  }
  SECTION("all errors are ModelError") {
    auto d = valid_data();
    d.horizon = 0;
    CHECK_THROWS_AS(TabularRmdp(d), ModelError);
  }
}

TEST_CASE("each check of A^s, T and R(s, a, s') gives its whole message", "[tabular]") {
  // The whole text, not a part: the labels of the state and the action are made only when a
  // check fails, and must read as they always have.
  const std::string at_s0_right = "invalid RMDP: state 0 (at(s0)), action 0 (right)";
  SECTION("probabilities that do not sum to 1") {
    auto d = valid_data();
    d.outcome_probability[1] = 0.4;
    CHECK_THROWS_WITH(TabularRmdp(d), at_s0_right +
                                          ": outcome probabilities sum to 0.90000000000000002, "
                                          "expected 1 (tolerance 1e-9)");
  }
  SECTION("a probability outside [0, 1]") {
    auto d = valid_data();
    d.outcome_probability = {-0.5, 1.5, 1.0};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      at_s0_right + ": T(s, a, s') = -0.5 for next state 0 is not in [0, 1]");
  }
  SECTION("a pair without outcomes") {
    auto d = valid_data();
    d.outcome_offset = {0, 2, 2};
    d.outcome_state = {0, 1};
    d.outcome_probability = {0.5, 0.5};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      "invalid RMDP: state 0 (at(s0)), action 1 (stay) has no outcome");
  }
  SECTION("an unknown next state") {
    auto d = valid_data();
    d.outcome_state[1] = 7;
    CHECK_THROWS_WITH(TabularRmdp(d), at_s0_right + " leads to state id 7 (only 2 states)");
  }
  SECTION("next states out of order") {
    auto d = valid_data();
    d.outcome_state = {1, 0, 0};
    CHECK_THROWS_WITH(
        TabularRmdp(d),
        at_s0_right + ": outcomes must list distinct next states in increasing order");
  }
  SECTION("an unknown action") {
    auto d = valid_data();
    d.pair_action[1] = 5;
    CHECK_THROWS_WITH(TabularRmdp(d),
                      "invalid RMDP: state 0 (at(s0)) allows action id 5, but "
                      "there are only 2 actions");
  }
  SECTION("allowed actions out of order") {
    auto d = valid_data();
    d.pair_action = {1, 0};
    CHECK_THROWS_WITH(
        TabularRmdp(d),
        "invalid RMDP: state 0 (at(s0)): allowed actions must be strictly increasing");
  }
  SECTION("R(s, a, s') that is not finite") {
    auto d = valid_data();
    d.outcome_reward = {0.0, std::numeric_limits<double>::infinity(), 0.0};
    CHECK_THROWS_WITH(TabularRmdp(d), at_s0_right + ": R(s, a, s') is not finite");
  }
  SECTION("a goal or terminal state that is not absorbing") {
    auto d = valid_data();
    d.pair_offset = {0, 2, 3};
    d.pair_action = {0, 1, 0};
    d.outcome_offset = {0, 2, 3, 4};
    d.outcome_state = {0, 1, 0, 0};
    d.outcome_probability = {0.5, 0.5, 1.0, 1.0};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      "invalid RMDP: state 1 (at(s1)), action 0 (right): a goal state must be "
                      "absorbing (T(s, a, s) = 1), but it leads to state 0");
    d.goal = {false, false};
    d.terminal = {false, true};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      "invalid RMDP: state 1 (at(s1)), action 0 (right): a terminal state must be "
                      "absorbing (T(s, a, s) = 1), but it leads to state 0");
  }
  SECTION("a state that is neither a goal nor has an action") {
    auto d = valid_data();
    d.goal = {false, false};
    CHECK_THROWS_WITH(TabularRmdp(d),
                      "invalid RMDP: state 1 (at(s1)) is not a goal state and has no allowed "
                      "action");
  }
  SECTION("pair offsets that decrease, in a later state") {
    auto d = rmdp::test::make_chain(3, 0.5, 0.9).data();
    REQUIRE(d.pair_offset == std::vector<std::size_t>{0, 2, 4, 4});
    d.pair_offset = {0, 2, 1, 4};
    CHECK_THROWS_WITH(TabularRmdp(d), "invalid RMDP: pair_offset decreases at state 1 (at(s1))");
  }
}

TEST_CASE("the compact arrays are the ones A^s, the outcomes and the flags read", "[tabular]") {
  const TabularRmdp cliff = rmdp::test::make_cliff(0.9, 0.9);
  const TabularRmdp chain = rmdp::test::make_chain(30, 0.5, 0.9);
  for (const TabularRmdp* m : {&cliff, &chain}) {
    REQUIRE(m->pair_offsets().size() == m->num_states() + 1);
    REQUIRE(m->pair_actions().size() == m->num_pairs());
    REQUIRE(m->outcome_offsets().size() == m->num_pairs() + 1);
    REQUIRE(m->outcome_table().size() == m->num_transitions());
    CHECK(m->pair_offsets().back() == m->num_pairs());
    CHECK(m->outcome_offsets().back() == m->num_transitions());
    for (rmdp::StateId s = 0; s < m->num_states(); ++s) {
      CHECK(m->pair_offsets()[s] == m->pair_begin(s));
      CHECK(m->pair_actions().data() + m->pair_offsets()[s] == m->allowed_actions(s).data());
      CHECK(m->state_rewards()[s] == m->state_reward(s));
      CHECK((m->goal_flags()[s] == 1) == m->is_goal(s));
      CHECK((m->end_flags()[s] == 1) == m->is_terminal(s));
    }
    for (std::size_t p = 0; p < m->num_pairs(); ++p)
      CHECK(m->outcome_table().data() + m->outcome_offsets()[p] == m->outcomes(p).data());
  }
}
