// Lowered PPDDL domains through the DSL's checker and compiler: the states and transitions of
// small domains, counted by hand.

#include <catch2/catch.hpp>
#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

using namespace rmdp;

namespace {

domain::CompiledTask compile(const std::string& domain_text, const std::string& problem_text) {
  return domain::compile(
      domain::check(ppddl::lower_text(domain_text, "d.pddl", problem_text, "p.pddl")));
}

// A corridor c1 - c2 - c3: moving succeeds with 0.8, else nothing happens; the goal is c3.
const char* const corridor = R"(
(define (domain corridor)
  (:requirements :strips :typing :probabilistic-effects)
  (:types cell)
  (:predicates (at ?c - cell) (adjacent ?a - cell ?b - cell))
  (:action move
    :parameters (?from - cell ?to - cell)
    :precondition (and (at ?from) (adjacent ?from ?to))
    :effect (probabilistic 0.8 (and (at ?to) (not (at ?from))))))
)";

const char* const corridor_problem = R"(
(define (problem three) (:domain corridor)
  (:objects c1 c2 c3 - cell)
  (:init (at c1) (adjacent c1 c2) (adjacent c2 c1) (adjacent c2 c3) (adjacent c3 c2))
  (:goal (at c3)))
)";

}  // namespace

TEST_CASE("a lowered STRIPS domain compiles to its states and transitions", "[ppddl][compile]") {
  const domain::CompiledTask task = compile(corridor, corridor_problem);
  const model::TabularRmdp& m = task.model;
  REQUIRE(m.num_states() == 3);  // at(c1), at(c2), at(c3)
  CHECK(m.num_actions() == 3);   // the moves allowed outside the goal: c1-c2, c2-c1, c2-c3
  std::size_t goals = 0;
  for (StateId s = 0; s < m.num_states(); ++s) goals += m.is_goal(s);
  CHECK(goals == 1);
  CHECK(m.discount() == Approx(0.95));
  CHECK(m.horizon() == 100);
  // b0 = {at(c1)}: one allowed move, to c2 with 0.8, staying with 0.2.
  StateId start = 0;
  for (StateId s = 0; s < m.num_states(); ++s)
    if (m.initial_distribution()[s] == 1.0) start = s;
  REQUIRE(m.allowed_actions(start).size() == 1);
  const auto outcomes = m.outcomes(m.pair_begin(start));
  REQUIRE(outcomes.size() == 2);
  double stay = 0.0;
  for (const auto& o : outcomes)
    if (o.state == start) stay = o.probability;
  CHECK(stay == Approx(0.2));
}

namespace {

// From a (with fuel), one drive: to b without fuel (0.25), a dead end, or to the goal c (0.75).
// Driving costs 1 (a decrease of the reward), the goal pays 10 on entry.
const char* const trip = R"(
(define (domain trip)
  (:requirements :rewards :probabilistic-effects)
  (:predicates (at-a) (at-b) (at-c) (fuel))
  (:action drive
    :precondition (and (at-a) (fuel))
    :effect (and (decrease (reward) 1) (not (at-a))
                 (probabilistic 0.25 (and (at-b) (not (fuel))) 0.75 (at-c)))))
(define (problem go) (:domain trip)
  (:init (at-a) (fuel))
  (:goal (at-c))
  (:goal-reward 10)
  (:metric maximize (reward)))
)";

}  // namespace

TEST_CASE("a dead end is terminal; action rewards and the goal reward are paid",
          "[ppddl][compile]") {
  const domain::CompiledTask task = compile(trip, "");
  const model::TabularRmdp& m = task.model;
  REQUIRE(m.num_states() == 3);
  StateId start = 0;
  for (StateId s = 0; s < m.num_states(); ++s)
    if (m.initial_distribution()[s] == 1.0) start = s;
  REQUIRE(m.allowed_actions(start).size() == 1);
  const auto outcomes = m.outcomes(m.pair_begin(start));
  REQUIRE(outcomes.size() == 2);
  for (const auto& o : outcomes) {
    // An outcome's reward is R(s, a, s') + R(s'): -1 for driving, +10 on entering the goal.
    if (m.is_goal(o.state)) {
      CHECK(o.reward == Approx(9.0));
      CHECK(o.probability == Approx(0.75));
      CHECK(m.state_reward(o.state) == Approx(10.0));
    } else {
      CHECK(o.reward == Approx(-1.0));
      CHECK(o.probability == Approx(0.25));
      CHECK(m.is_terminal(o.state));  // b without fuel: no action, not a goal
      CHECK(m.state_reward(o.state) == 0.0);
    }
  }
  CHECK(m.state_reward(start) == 0.0);
}
