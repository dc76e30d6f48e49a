// Lowered PPDDL domains through the DSL's checker and compiler: the states and transitions of
// small domains, counted by hand.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"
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

TEST_CASE("a dead end is terminal, action rewards and the goal reward are paid",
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

namespace {

// Two lamps; the effects exercise mdpsim's semantics as the compiler applies them.
const char* const lamps = R"(
(define (domain lamps)
  (:requirements :adl :probabilistic-effects :rewards)
  (:types lamp)
  (:predicates (on ?l - lamp) (broken ?l - lamp) (done))
  (:action toggle :parameters (?l - lamp)            ; both conditions are read before the action
    :effect (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l))))
  (:action all-off :precondition (exists (?l - lamp) (on ?l))
    :effect (forall (?l - lamp) (not (on ?l))))
  (:action flicker :parameters (?l - lamp)           ; two independent probabilistic effects
    :precondition (not (broken ?l))
    :effect (and (probabilistic 0.5 (on ?l))
                 (probabilistic 0.5 (and (broken ?l) (decrease (reward) 3)))))
  (:action refresh :parameters (?l - lamp)           ; the add wins over the delete
    :precondition (on ?l) :effect (and (not (on ?l)) (on ?l))))
(define (problem two) (:domain lamps)
  (:objects l1 l2 - lamp) (:init) (:goal (done)))
)";

/// Each allowed action of s with its successors: "action: {atoms} p r, ..." per line, sorted.
std::string transitions(const model::TabularRmdp& m, StateId s) {
  std::vector<std::string> lines;
  const auto allowed = m.allowed_actions(s);
  for (std::size_t k = 0; k < allowed.size(); ++k) {
    std::vector<std::string> outs;
    for (const auto& o : m.outcomes(m.pair_begin(s) + k)) {
      std::ostringstream out;
      out << model::to_string(m.state_description(o.state), m.state_atoms()) << " " << o.probability
          << " " << o.reward;
      outs.push_back(out.str());
    }
    std::sort(outs.begin(), outs.end());
    std::string line = m.action_atoms().to_string(m.action_description(allowed[k])) + ":";
    for (const std::string& o : outs) line += " " + o + ",";
    lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end());
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

StateId state_named(const model::TabularRmdp& m, const std::string& description) {
  for (StateId s = 0; s < m.num_states(); ++s)
    if (model::to_string(m.state_description(s), m.state_atoms()) == description) return s;
  std::string known;
  for (StateId s = 0; s < m.num_states(); ++s)
    known += " [" + model::to_string(m.state_description(s), m.state_atoms()) + "]";
  FAIL("no state " << description << " among" << known);
  return 0;
}

}  // namespace

TEST_CASE("when, forall and independent probabilistic effects compile as mdpsim applies them",
          "[ppddl][compile]") {
  const domain::CompiledTask task = compile(lamps, "");
  const model::TabularRmdp& m = task.model;
  CHECK(m.num_states() == 16);  // every subset of on(l1), on(l2), broken(l1), broken(l2)
  // From b0 (all off, none broken): a toggle lights its lamp; a flicker is the product of its
  // two halves, -3 with the breaking.
  CHECK(transitions(m, state_named(m, "⊤")) ==
        "flicker(l1): broken(l1) 0.25 -3, on(l1) 0.25 0, on(l1) ∧ broken(l1) 0.25 -3, ⊤ 0.25 0,\n"
        "flicker(l2): broken(l2) 0.25 -3, on(l2) 0.25 0, on(l2) ∧ broken(l2) 0.25 -3, ⊤ 0.25 0,\n"
        "toggle(l1): on(l1) 1 0,\n"
        "toggle(l2): on(l2) 1 0,\n");
  // With l1 on: toggling turns it off (the second condition is read before the first effect),
  // all-off turns every lamp off, refresh keeps it on.
  CHECK(transitions(m, state_named(m, "on(l1)")) ==
        "all_off: ⊤ 1 0,\n"
        "flicker(l1): on(l1) 0.5 0, on(l1) ∧ broken(l1) 0.5 -3,\n"
        "flicker(l2): on(l1) 0.25 0, on(l1) ∧ broken(l2) 0.25 -3, on(l1) ∧ on(l2) 0.25 0, on(l1) ∧ "
        "on(l2) ∧ broken(l2) 0.25 -3,\n"
        "refresh(l1): on(l1) 1 0,\n"
        "toggle(l1): ⊤ 1 0,\n"
        "toggle(l2): on(l1) ∧ on(l2) 1 0,\n");
}

TEST_CASE("an untyped domain: every object is an object, parameters may bind the same one",
          "[ppddl][compile]") {
  const char* const text = R"(
(define (domain swap)
  (:predicates (holds ?a ?b))
  (:action pass :parameters (?a ?b) :precondition (holds ?a ?b)
    :effect (and (not (holds ?a ?b)) (holds ?b ?a))))
(define (problem two) (:domain swap)
  (:objects x y) (:init (holds x y) (holds x x)) (:goal (and (holds y x) (holds x x))))
)";
  const domain::CompiledTask task = compile(text, "");
  const model::TabularRmdp& m = task.model;
  // pass(x, x) keeps holds(x, x) (the add wins), pass(x, y) reaches the goal.
  REQUIRE(m.num_states() == 2);
  CHECK(transitions(m, state_named(m, "holds(x,x) ∧ holds(x,y)")) ==
        "pass(x,x): holds(x,x) ∧ holds(x,y) 1 0,\n"
        "pass(x,y): holds(x,x) ∧ holds(y,x) 1 0,\n");
}

TEST_CASE("either types: a union of its members, which have several supertypes",
          "[ppddl][compile]") {
  // A parameter of (either passenger staff) ranges over both; an attendant (a passenger and a
  // staff member) is counted once; forall over the union reaches every member's objects.
  const char* const text = R"(
(define (domain crew)
  (:types passenger staff - object attendant - (either passenger staff))
  (:predicates (aboard ?p - (either passenger staff)) (all-aboard))
  (:action board :parameters (?p - (either staff passenger)) :precondition (not (aboard ?p))
    :effect (aboard ?p))
  (:action check :precondition (forall (?p - (either passenger staff)) (aboard ?p))
    :effect (all-aboard)))
(define (problem p) (:domain crew)
  (:objects ann - passenger sam - staff tim - attendant) (:init) (:goal (all-aboard)))
)";
  const domain::CompiledTask task = compile(text, "");
  const model::TabularRmdp& m = task.model;
  CHECK(m.num_states() == 9);  // the 8 subsets of three aboard, then all-aboard (a goal)
  CHECK(transitions(m, state_named(m, "⊤")) ==
        "board(ann): aboard(ann) 1 0,\n"
        "board(sam): aboard(sam) 1 0,\n"
        "board(tim): aboard(tim) 1 0,\n");
}

TEST_CASE("the checker's errors on a lowered domain name the .pddl file", "[ppddl][compile]") {
  const char* const domain =
      "(define (domain d) (:types a b)\n  (:predicates (p ?x - a))\n"
      "  (:action x :parameters (?x - a) :effect (p ?x)))";
  const char* const problem =
      "(define (problem q) (:domain d)\n  (:objects o - b)\n"
      "  (:init (p o)) (:goal (p o)))";
  try {
    domain::check(ppddl::lower_text(domain, "d.pddl", problem, "p.pddl"));
    FAIL("no error");
  } catch (const rmdp::Error& e) {
    CHECK_THAT(e.what(), Catch::Matchers::StartsWith(
                             "p.pddl:3:13: error: type mismatch: argument 1 of 'p' must be of "
                             "type 'a', but 'o' is of type 'b'"));
  }
}

namespace {

namespace ast = dsl::ast;

/// The lowered tree as the DSL compiles it with every parameter's type guard first: the actions'
/// guarded preconditions dropped (the compiler then writes the guards before the precondition)
/// and the dead-end condition rebuilt with the guards before each precondition.
ast::File guards_first(ast::File file) {
  std::string goal, allowed;
  for (ast::Item& item : file.items) {
    if (auto* a = std::get_if<ast::Action>(&item)) {
      a->guarded_precondition.reset();
      std::string text;
      for (const ast::ActionParam& p : a->parameters)
        text += (text.empty() ? "" : ", ") + p.type.name + "(" + p.variable.name + ")";
      if (a->precondition) text += (text.empty() ? "" : ", ") + a->precondition->text;
      allowed += (allowed.empty() ? "(" : " ; (") + (text.empty() ? "true" : text) + ")";
    }
    if (const auto* g = std::get_if<ast::Goal>(&item)) goal = g->condition.text;
  }
  for (ast::Item& item : file.items)
    if (auto* t = std::get_if<ast::Terminal>(&item))
      t->condition.text = "\\+ (" + goal + "), \\+ (" + allowed + ")";
  return file;
}

std::size_t guarded_actions(const ast::File& file) {
  return static_cast<std::size_t>(
      std::count_if(file.items.begin(), file.items.end(), [](const ast::Item& item) {
        const auto* a = std::get_if<ast::Action>(&item);
        return a && a->guarded_precondition;
      }));
}

/// Two compilations of one domain are the same model: the same numbering of states and actions,
/// the same transitions, rewards, goals, terminal states and b0.
void check_same_model(const model::TabularRmdp& a, const model::TabularRmdp& b) {
  const model::TabularRmdpData x = a.data(), y = b.data();
  REQUIRE(x.state_descriptions.size() == y.state_descriptions.size());
  for (std::size_t s = 0; s < x.state_descriptions.size(); ++s)
    CHECK(model::to_string(x.state_descriptions[s], *x.state_atoms) ==
          model::to_string(y.state_descriptions[s], *y.state_atoms));
  REQUIRE(x.action_descriptions.size() == y.action_descriptions.size());
  for (std::size_t k = 0; k < x.action_descriptions.size(); ++k)
    CHECK(x.action_atoms->to_string(x.action_descriptions[k]) ==
          y.action_atoms->to_string(y.action_descriptions[k]));
  CHECK(x.pair_offset == y.pair_offset);
  CHECK(x.pair_action == y.pair_action);
  CHECK(x.outcome_offset == y.outcome_offset);
  CHECK(x.outcome_state == y.outcome_state);
  CHECK(x.outcome_probability == y.outcome_probability);
  CHECK(x.outcome_reward == y.outcome_reward);
  CHECK(x.state_reward == y.state_reward);
  CHECK(x.goal == y.goal);
  CHECK(x.terminal == y.terminal);
  CHECK(x.initial == y.initial);
}

// Robots and a box in two rooms, whose preconditions put guards in every position: a parameter
// bound by an atom whose argument type is a supertype (`in` takes any thing), one bound only
// under a negation (lock), parameters compared by `=` (hand), no leading atom at all (drop), an
// exists, and an atom naming a constant. A guard moved past a negation or an `=`, or dropped
// after an atom of a wider type, changes the model.
const char* const robots = R"(
(define (domain robots)
  (:requirements :typing :negative-preconditions :equality :existential-preconditions
                 :probabilistic-effects)
  (:types robot box - thing room)
  (:constants r1 - room)
  (:predicates (in ?t - thing ?r - room) (holding ?r - robot ?b - box) (free ?r - robot)
               (locked ?r - room) (door ?a ?b - room))
  (:action go :parameters (?r - robot ?from ?to - room)
    :precondition (and (in ?r ?from) (door ?from ?to) (not (locked ?to)))
    :effect (and (not (in ?r ?from)) (in ?r ?to)))
  (:action pick :parameters (?r - robot ?b - box ?x - room)
    :precondition (and (free ?r) (in ?b ?x) (in ?r ?x))
    :effect (and (not (free ?r)) (holding ?r ?b) (not (in ?b ?x))))
  (:action drop :parameters (?r - robot ?b - box ?x - room)
    :precondition (and (not (free ?r)) (holding ?r ?b) (in ?r ?x))
    :effect (and (free ?r) (not (holding ?r ?b)) (in ?b ?x)))
  (:action lock :parameters (?r - robot ?x - room)
    :precondition (and (free ?r) (not (locked ?x)))
    :effect (probabilistic 0.5 (locked ?x)))
  (:action unlock :parameters (?r - robot ?x - room)
    :precondition (and (locked ?x) (exists (?y - room) (and (door ?y ?x) (in ?r ?y))))
    :effect (not (locked ?x)))
  (:action hand :parameters (?a ?b - robot ?x - box)
    :precondition (and (holding ?a ?x) (free ?b) (not (= ?a ?b)))
    :effect (and (not (holding ?a ?x)) (holding ?b ?x) (free ?a) (not (free ?b))))
  (:action rest :parameters (?r - robot)
    :precondition (and (in ?r r1) (free ?r))
    :effect (not (locked r1))))
(define (problem two) (:domain robots)
  (:objects a1 a2 - robot b1 - box r2 - room)
  (:init (in a1 r1) (in a2 r2) (in b1 r1) (free a1) (free a2) (door r1 r2) (door r2 r1))
  (:goal (and (holding a2 b1) (locked r1))))
)";

}  // namespace

TEST_CASE("the guards after the leading atoms compile the model of the guards first",
          "[ppddl][compile]") {
  // The same states in the same order, the same actions and transitions: the placement changes
  // only how fast a state's actions are found.
  const auto check_file = [](const ast::File& lowered) {
    INFO(lowered.path);
    CHECK(guarded_actions(lowered) > 0);
    const domain::CompiledTask placed = domain::compile(domain::check(lowered));
    const domain::CompiledTask first = domain::compile(domain::check(guards_first(lowered)));
    check_same_model(placed.model, first.model);
    return placed.model.num_states();
  };
  CHECK(check_file(ppddl::lower_text(robots, "robots.pddl", "", "")) > 20);
  check_file(ppddl::lower_text(corridor, "d.pddl", corridor_problem, "p.pddl"));
  check_file(ppddl::lower_text(lamps, "lamps.pddl", "", ""));
  const std::filesystem::path shipped =
      std::filesystem::path(RMDP_SOURCE_DIR) / "domains" / "ppddl";
  check_file(ppddl::load(shipped / "triangle_tire" / "domain.pddl",
                         shipped / "triangle_tire" / "p02.pddl"));
  check_file(ppddl::load(shipped / "exploding_blocks" / "p02.pddl", ""));
  check_file(
      ppddl::load(shipped / "elevators" / "domain.pddl", shipped / "elevators" / "p01.pddl"));
}
