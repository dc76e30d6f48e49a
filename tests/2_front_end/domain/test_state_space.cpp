#include <catch2/catch.hpp>

#include <stdexcept>

#include "../../../src/2_front_end/domain/state_space.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "support/small_models.hpp"

using namespace rmdp;
using Catch::Matchers::Contains;

namespace {

// A three-state chain as the search would find it: s0 and s1 expanded, s2 a goal. The action
// atoms are 0 (right) and 1 (stay).
struct Search {
  test::ChainVocabulary v{3};
  domain::Domain d;
  domain::StateSpace space{10000, {}};
  std::size_t s0 = 0, s1 = 0, s2 = 0;

  Search() {
    d.discount = 0.9;
    d.horizon = 20;
    s0 = space.intern(domain::FluentSet{v.states->id({v.at, {0}})});
    space.add_initial(s0, 1.0);
    s1 = space.intern(domain::FluentSet{v.states->id({v.at, {1}})});
    s2 = space.intern(domain::FluentSet{v.states->id({v.at, {2}})});
    for (const std::size_t s : {s0, s1, s2})
      space.set_state(s, space.fluents(s), s == s2 ? 1.0 : 0.0, s == s2);
  }
};

}  // namespace

TEST_CASE("the state space numbers fluent sets in the order found and keeps each once",
          "[state_space]") {
  Search search;
  domain::StateSpace& space = search.space;
  CHECK(search.s0 == 0);
  CHECK(search.s1 == 1);
  CHECK(search.s2 == 2);
  const domain::FluentSet first(space.fluents(0).begin(), space.fluents(0).end());
  CHECK(space.intern(space.fluents(1)) == 1);  // known: not queued again
  CHECK(space.size() == 3);
  // More states than the index's first slots: it grows, and every state keeps its number.
  for (AtomId a = 0; a < 3000; ++a) CHECK(space.intern(domain::FluentSet{a, 10000 + a}) == 3 + a);
  CHECK(space.size() == 3003);
  for (AtomId a = 0; a < 3000; ++a) CHECK(space.intern(domain::FluentSet{a, 10000 + a}) == 3 + a);
  CHECK(space.intern(domain::FluentSet{}) == 3003);  // the empty set is a state too
  CHECK(space.intern(domain::FluentSet{}) == 3003);
  CHECK(space.size() == 3004);
  const domain::Fluents again = space.fluents(0);
  CHECK(domain::FluentSet(again.begin(), again.end()) == first);
  const domain::Fluents later = space.fluents(2999 + 3);
  CHECK(domain::FluentSet(later.begin(), later.end()) == domain::FluentSet{2999, 12999});
  CHECK(space.next_queued() == 0);
  CHECK(space.next_queued() == 1);
  CHECK(space.has_queued());
}

TEST_CASE("the state space stops at max_states with the memory found so far", "[state_space]") {
  domain::StateSpace space{2, {}};
  CHECK(space.intern(domain::FluentSet{1}) == 0);
  CHECK(space.intern(domain::FluentSet{2}) == 1);
  CHECK(space.intern(domain::FluentSet{1}) == 0);  // a known state is no new one
  CHECK_THROWS_WITH(space.intern(domain::FluentSet{3}),
                    Contains("more than 2 reachable states (CompileOptions::max_states)"));
  CHECK(space.size() == 2);
}

TEST_CASE("the state space takes a state's transitions after those of the states before it",
          "[state_space]") {
  domain::StateSpace space{10, {}};
  for (AtomId a = 0; a < 3; ++a) space.intern(domain::FluentSet{a});
  space.add_transition(0, {0, 1, 1.0, 0.0});
  space.add_transition(2, {0, 1, 1.0, 0.0});
  CHECK_THROWS_AS(space.add_transition(1, {0, 1, 1.0, 0.0}), std::logic_error);
  CHECK(space.transitions() == 2);
}

TEST_CASE("building numbers actions by atom id and merges equal outcomes in the order added",
          "[state_space]") {
  Search search;
  domain::StateSpace& space = search.space;
  // Added out of order: stay (atom 1) before right (atom 0), and right's s1 in two parts.
  space.add_transition(0, {1, 0, 1.0, -1.0});
  space.add_transition(0, {0, 1, 0.25, -1.0});
  space.add_transition(0, {0, 0, 0.5, -1.0});
  space.add_transition(0, {0, 1, 0.25, -1.0});
  space.add_transition(1, {0, 2, 1.0, 0.0});
  domain::CompileStatistics statistics;
  const model::TabularRmdp m = space.build(search.d, search.v.states, search.v.actions, statistics);
  CHECK(statistics.states == 3);
  CHECK(statistics.ground_actions == 2);
  CHECK(statistics.pairs == 3);
  CHECK(statistics.transitions == 4);
  CHECK(space.size() == 3);  // still known after the search is consumed
  REQUIRE(m.allowed_actions(0).size() == 2);
  CHECK(m.action_description(0) == 0);
  CHECK(m.action_description(1) == 1);
  const auto right = m.outcomes(m.pair_index(0, 0));
  REQUIRE(right.size() == 2);
  CHECK(right[0].state == 0);
  CHECK(right[0].probability == 0.5);
  CHECK(right[1].state == 1);
  CHECK(right[1].probability == 0.5);
  CHECK(m.data().outcome_reward == std::vector<double>{-1.0, -1.0, -1.0, 0.0});
  CHECK(m.outcomes(m.pair_index(1, 0))[0].reward == 1.0);  // R(s2) on entry
  CHECK(m.is_goal(2));
  CHECK(m.initial_distribution()[0] == 1.0);
  CHECK(m.discount() == 0.9);
  CHECK(m.horizon() == 20);
  CHECK_FALSE(m.has_terminal_states());
}

TEST_CASE("building refuses one next state reached with two rewards, and a dead end",
          "[state_space]") {
  SECTION("two rewards") {
    Search search;
    search.space.add_transition(0, {0, 1, 0.5, -1.0});
    search.space.add_transition(0, {0, 1, 0.5, -2.0});
    search.space.add_transition(1, {0, 2, 1.0, 0.0});
    domain::CompileStatistics statistics;
    CHECK_THROWS_WITH(search.space.build(search.d, search.v.states, search.v.actions, statistics),
                      Contains("state 0, action 0 reaches state 1 with two different rewards"));
  }
  SECTION("a dead end") {
    Search search;
    search.space.add_transition(0, {0, 1, 1.0, 0.0});
    domain::CompileStatistics statistics;
    CHECK_THROWS_WITH(search.space.build(search.d, search.v.states, search.v.actions, statistics),
                      Contains("the reachable state at(s1) is not a goal"));
  }
}

TEST_CASE("building numbers the actions used by atom id in a huge action base as in a small one",
          "[state_space]") {
  // 400 cells and jump(cell, cell): 160,000 ground actions, of which the transitions use three.
  test::ChainVocabulary v{400};
  const PredicateId jump =
      v.vocabulary->add_predicate("jump", model::PredicateKind::action,
                                  {v.vocabulary->predicate(v.at).argument_types[0],
                                   v.vocabulary->predicate(v.at).argument_types[0]});
  const auto actions =
      std::make_shared<model::HerbrandBase>(v.vocabulary, model::PredicateKind::action);
  REQUIRE(actions->size() > 65536 * 2);
  const AtomId far = actions->id({jump, {399, 0}}), near = actions->id({jump, {0, 1}});
  domain::Domain d;
  d.discount = 0.9;
  d.horizon = 10;
  domain::StateSpace space{10, {}};
  const std::size_t s0 = space.intern(domain::FluentSet{v.states->id({v.at, {0}})});
  const std::size_t s1 = space.intern(domain::FluentSet{v.states->id({v.at, {1}})});
  space.add_initial(s0, 1.0);
  for (const std::size_t s : {s0, s1}) space.set_state(s, space.fluents(s), 0.0, s == s1);
  space.add_transition(s0, {far, s1, 1.0, 0.0});
  space.add_transition(s0, {near, s1, 1.0, 0.0});
  space.add_transition(s0, {0, s0, 1.0, 0.0});  // right
  domain::CompileStatistics statistics;
  const model::TabularRmdp m = space.build(d, v.states, actions, statistics);
  REQUIRE(m.num_actions() == 3);
  CHECK(m.action_description(0) == 0);
  CHECK(m.action_description(1) == near);
  CHECK(m.action_description(2) == far);
  CHECK(m.action_name(2) == "jump(s399,s0)");
  REQUIRE(m.allowed_actions(0).size() == 3);
  CHECK(m.outcomes(m.pair_index(0, 0))[0].state == 0);
  CHECK(m.outcomes(m.pair_index(0, 2))[0].state == 1);
}
