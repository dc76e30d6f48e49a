// Each construct of the PPDDL fragment and its lowering into the DSL's tree (as text, see
// render.hpp; docs/ppddl.md states the rules these tests pin down).

#include <catch2/catch.hpp>
#include <string>

#include "render.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

using rmdp::ppddl::lower_text;
using rmdp::ppddl::LoweringSettings;
using rmdp::test::ppddl::render;
namespace ast = rmdp::dsl::ast;

namespace {

/// The rendered lowering of a domain (with its items) and a problem (with its items), both in one
/// text, keeping only the lines that start with one of `prefixes`.
std::string lowered(const std::string& domain_items, const std::string& problem_items,
                    const std::vector<std::string>& prefixes, const LoweringSettings& s = {}) {
  const std::string text = "(define (domain d) " + domain_items + ")\n(define (problem p) " +
                           "(:domain d) " + problem_items + ")\n";
  const std::string all = render(lower_text(text, "x.pddl", "", "", s));
  std::string out;
  std::size_t begin = 0;
  while (begin < all.size()) {
    const std::size_t end = all.find('\n', begin);
    const std::string line = all.substr(begin, end - begin);
    for (const std::string& p : prefixes)
      if (line.rfind(p, 0) == 0) {
        out += line + "\n";
        break;
      }
    begin = end + 1;
  }
  return out;
}

/// Each action's guarded precondition (what is compiled), "name: text" per line; "name: -" for
/// an action without one (no parameters: its precondition is compiled as it is).
std::string guarded_preconditions(const std::string& domain_items,
                                  const std::string& problem_items) {
  const std::string text = "(define (domain d) " + domain_items + ")\n(define (problem p) " +
                           "(:domain d) " + problem_items + ")\n";
  std::string out;
  for (const ast::Item& item : lower_text(text, "x.pddl", "", "").items)
    if (const auto* a = std::get_if<ast::Action>(&item))
      out += a->name.name + ": " +
             (a->guarded_precondition ? a->guarded_precondition->text : std::string("-")) + "\n";
  return out;
}

const char* const one_file = R"(
(define (domain switch)
  (:predicates (on))
  (:action flip :effect (on)))
(define (problem first) (:domain switch) (:init) (:goal (on)))
(define (problem second) (:domain switch) (:init (on)) (:goal (on)))
)";

}  // namespace

TEST_CASE("domain and problem in one text, LoweringSettings::problem picks one of several",
          "[ppddl][lowering]") {
  LoweringSettings s;
  s.problem = "SECOND";  // names are case-insensitive
  const std::string text = render(lower_text(one_file, "both.pddl", "", "", s));
  CHECK(text.find("initial { 1: on; }") != std::string::npos);
  s.problem = "first";
  CHECK(render(lower_text(one_file, "both.pddl", "", "", s)).find("initial { 1: ; }") !=
        std::string::npos);
  CHECK_THROWS_WITH(lower_text(one_file, "both.pddl", "", ""),
                    "LoweringSettings::problem must name one of the problems both.pddl holds "
                    "(first, second)");
  s.problem = "third";
  CHECK_THROWS_WITH(lower_text(one_file, "both.pddl", "", "", s),
                    "LoweringSettings::problem 'third' is no problem of both.pddl (its "
                    "problems: first, second)");
}

TEST_CASE("names are lower-cased with '-' as '_', comments are skipped", "[ppddl][lowering]") {
  CHECK(lowered("(:Predicates (Is-On ?X)) ; a comment (with parentheses\n"
                "(:ACTION Turn-On :Parameters (?Lamp) :effect (IS-ON ?lamp))",
                "(:objects Lamp-1) (:init) (:goal (is-on lamp-1))",
                {"fluent", "action", "constants", "goal"}) ==
        "constants { lamp_1 : object; }\n"
        "fluent is_on(object);\n"
        "action turn_on(X_lamp : object) { outcome 1 { add is_on(X_lamp); } }\n"
        "goal {| is_on(lamp_1) |};\n");
}

TEST_CASE("types: several supertypes, either in :types and in parameters", "[ppddl][lowering]") {
  CHECK(lowered("(:types car truck - vehicle vehicle place - object amphibian - (either car boat) "
                "boat amphibian - ship ship)"
                "(:predicates (at ?v - (either car truck) ?p - place))"
                "(:action go :parameters (?v - (either truck car) ?p - place) :effect (at ?v ?p))",
                "(:init) (:goal (and))", {"type", "fluent", "action"}) ==
        "type object;\n"
        "type car < vehicle, either_car_truck;\n"
        "type truck < vehicle, either_car_truck;\n"
        "type vehicle < object;\n"
        "type place < object;\n"
        "type amphibian < car, boat, ship;\n"
        "type boat < ship;\n"
        "type ship < object;\n"
        "type either_car_truck < object;\n"
        "fluent at(either_car_truck, place);\n"
        "action go(X_v : either_car_truck, X_p : place) { outcome 1 { add at(X_v, X_p); } }\n");
}

TEST_CASE("a supertype named only after '-' is a type under object", "[ppddl][lowering]") {
  CHECK(lowered("(:types car truck - vehicle)", "(:init) (:goal (and))", {"type"}) ==
        "type object;\n"
        "type car < vehicle;\n"
        "type truck < vehicle;\n"
        "type vehicle < object;\n");
}

TEST_CASE("an either type with object is object", "[ppddl][lowering]") {
  CHECK(lowered("(:types t) (:predicates (p ?x - (either t object)))", "(:init) (:goal (and))",
                {"fluent", "static"}) == "static p(object);\n");
}

TEST_CASE("formulas: and, or, not, imply, exists, forall, = as Prolog", "[ppddl][lowering]") {
  const std::string domain =
      "(:requirements :adl) (:types t)"
      "(:predicates (p ?x - t) (q ?x - t ?y - t) (r))"
      "(:action a :parameters (?x - t ?y - t)"
      " :precondition (and (or (p ?x) (not (p ?y))) (imply (r) (q ?x ?y)) (not (= ?x ?y))"
      "  (= ?x c1) (exists (?z - t) (q ?x ?z)) (forall (?z ?w - t) (q ?z ?w))"
      "  (exists (?x) (p ?x)))"
      " :effect (r))";
  CHECK(lowered(domain, "(:objects c1 - t) (:init) (:goal (or))", {"action"}) ==
        "action a(X_x : t, X_y : t) { pre {| ((p(X_x) ; \\+ (p(X_y))), (\\+ (r) ; q(X_x, X_y)), "
        "\\+ (X_x == X_y), X_x == (c1), (q(X_x, X_z), t(X_z)), forall((t(X_z_2), t(X_w)), "
        "q(X_z_2, X_w)), (p(X_x_2), object(X_x_2))) |} outcome 1 { add r; } }\n");
  // An empty disjunction is false, an empty conjunction true (and no precondition at all).
  CHECK(lowered("(:predicates (r)) (:action a :precondition () :effect (r))",
                "(:init) (:goal (or))", {"action", "goal"}) ==
        "action a { outcome 1 { add r; } }\n"
        "goal {| fail |};\n");
}

TEST_CASE("a parameter's type guard follows the first leading atom that binds it",
          "[ppddl][lowering]") {
  // The triangle tire world's actions: the car's place is looked up, not every pair of places.
  const std::string tire =
      "(:types location)"
      "(:predicates (vehicle-at ?l - location) (spare-in ?l - location) (road ?a ?b - location)"
      " (not-flattire) (hasspare))"
      "(:action move-car :parameters (?from - location ?to - location)"
      " :precondition (and (vehicle-at ?from) (road ?from ?to) (not-flattire))"
      " :effect (and (vehicle-at ?to) (not (vehicle-at ?from))))"
      "(:action loadtire :parameters (?loc - location)"
      " :precondition (and (vehicle-at ?loc) (spare-in ?loc)) :effect (hasspare))"
      "(:action changetire :precondition (hasspare) :effect (not-flattire))";
  const std::string problem = "(:objects a b - location) (:init (vehicle-at a)) (:goal (hasspare))";
  CHECK(guarded_preconditions(tire, problem) ==
        "move_car: (vehicle_at(X_from), location(X_from), road(X_from, X_to), location(X_to), "
        "not_flattire)\n"
        "loadtire: (vehicle_at(X_loc), location(X_loc), spare_in(X_loc))\n"
        "changetire: -\n");
  // The precondition `rmdp translate` writes is the formula's, for the DSL to put guards first.
  CHECK(lowered(tire, problem, {"action move_car"}) ==
        "action move_car(X_from : location, X_to : location) { pre {| (vehicle_at(X_from), "
        "road(X_from, X_to), not_flattire) |} outcome 1 { add vehicle_at(X_to); del "
        "vehicle_at(X_from); } }\n");
  // The dead-end condition places them the same way.
  CHECK(lowered(tire, problem, {"terminal"}) ==
        "terminal {| \\+ (hasspare), \\+ ((vehicle_at(X_from), location(X_from), road(X_from, "
        "X_to), location(X_to), not_flattire) ; (vehicle_at(X_loc), location(X_loc), "
        "spare_in(X_loc)) ; hasspare) |};\n");
  // Nested conjunctions are leading atoms too; a guard stays even when the atom's argument has
  // the parameter's type (here a supertype: `thing` holds boxes as well).
  CHECK(guarded_preconditions("(:types robot box - thing room)"
                              "(:predicates (in ?t - thing ?r - room) (free ?r - robot))"
                              "(:action a :parameters (?r - robot ?x - room)"
                              " :precondition (and (and (free ?r)) (and (in ?r ?x))) :effect ())",
                              "(:init) (:goal (and))") ==
        "a: (free(X_r), robot(X_r), in(X_r, X_x), room(X_x))\n");
}

TEST_CASE("a guard that no leading atom binds stays before the first goal that is not an atom",
          "[ppddl][lowering]") {
  const std::string predicates =
      "(:requirements :adl) (:types t) (:constants c - t)"
      "(:predicates (p ?x - t) (q ?x - t ?y - t) (r))";
  const auto with = [&](const std::string& parameters, const std::string& precondition) {
    return guarded_preconditions(
        predicates + "(:action a :parameters (" + parameters + ")" +
            (precondition.empty() ? "" : " :precondition " + precondition) + " :effect (r))",
        "(:init) (:goal (r))");
  };
  // Bound only under a negation: `\+ p(X_y)` with X_y unbound would ask whether no p holds.
  CHECK(with("?x ?y - t", "(and (p ?x) (not (p ?y)))") ==
        "a: (p(X_x), t(X_x), t(X_y), \\+ (p(X_y)))\n");
  // No leading atom: every guard first, also before an atom after the negation; `==` needs both
  // sides bound.
  CHECK(with("?x ?y - t", "(and (not (= ?x ?y)) (p ?x) (q ?x ?y))") ==
        "a: (t(X_x), t(X_y), \\+ (X_x == X_y), p(X_x), q(X_x, X_y))\n");
  CHECK(with("?x - t", "(or (p ?x) (r))") == "a: (t(X_x), (p(X_x) ; r))\n");
  CHECK(with("?x - t", "(exists (?y - t) (q ?x ?y))") == "a: (t(X_x), (q(X_x, X_y), t(X_y)))\n");
  // An atom that names only a constant binds nothing; an atom after a non-atom is not leading.
  CHECK(with("?x ?y - t", "(and (p c) (q ?x c) (r) (not (r)) (p ?y))") ==
        "a: (p(c), q(X_x, c), t(X_x), r, t(X_y), \\+ (r), p(X_y))\n");
  // No precondition, or an empty one: the guards alone.
  CHECK(with("?x ?y - t", "") == "a: (t(X_x), t(X_y))\n");
  CHECK(with("?x - t", "(and)") == "a: t(X_x)\n");
}

TEST_CASE("effects: a top-level probabilistic of atoms is listed outcomes with the remainder",
          "[ppddl][lowering]") {
  CHECK(lowered("(:predicates (a) (b) (c))"
                "(:action x :effect (and (c) (probabilistic 0.5 (a) 1/4 (and (b) (not (c))))))",
                "(:init) (:goal (a))", {"action"}) ==
        "action x { outcome 0.5 { add c, a; } outcome 0.25 { add c, b; del c; } "
        "outcome 0.25 { add c; } }\n");
  // Probabilities that sum to one leave no remainder; .5 is spelt as the DSL reads it.
  CHECK(lowered("(:predicates (a) (b))"
                "(:action x :effect (probabilistic .5 (a) 0.5 (b)))",
                "(:init) (:goal (a))",
                {"action"}) == "action x { outcome 0.5 { add a; } outcome 0.5 { add b; } }\n");
  // 1 - 0.9 is spelt 0.1, not 0.09999999999999998.
  CHECK(lowered("(:predicates (a))(:action x :effect (probabilistic 0.9 (a)))",
                "(:init) (:goal (a))",
                {"action"}) == "action x { outcome 0.9 { add a; } outcome 0.1 { } }\n");
}

TEST_CASE("effects: when, forall, nested probabilistic become one outcome of nested statements",
          "[ppddl][lowering]") {
  CHECK(lowered("(:requirements :adl :probabilistic-effects) (:types t)"
                "(:predicates (p ?x - t) (q ?x - t) (done))"
                "(:action x :parameters (?x - t) :effect (and (done)"
                " (when (p ?x) (and (not (p ?x)) (q ?x)))"
                " (forall (?y - t) (when (and (q ?y) (not (= ?y ?x))) (not (q ?y))))"
                " (probabilistic 0.5 (probabilistic 0.2 (p ?x)) 0.25 (and))))",
                "(:init) (:goal (done))", {"action"}) ==
        "action x(X_x : t) { outcome 1 { add done; when {| p(X_x) |} { add q(X_x); del p(X_x); } "
        "forall (X_y : t) { when {| (q(X_y), \\+ (X_y == X_x)) |} { del q(X_y); } } "
        "probabilistic { 0.5 { probabilistic { 0.2 { add p(X_x); } } } 0.25 { } } } }\n");
}

TEST_CASE("rewards: increase and decrease of (reward), total-cost, goal reward",
          "[ppddl][lowering]") {
  // An unconditional reward of an action is `reward v on a`; inside an outcome, `reward v;`.
  CHECK(lowered("(:requirements :rewards) (:predicates (a) (b))"
                "(:action x :effect (and (increase (reward) 2) (decrease (reward) 0.5)"
                " (probabilistic 0.5 (and (a) (decrease (reward) 3)))))"
                "(:action y :effect (when (a) (increase (reward) 1)))",
                "(:init) (:goal (b)) (:goal-reward 10) (:metric maximize (reward))",
                {"action", "reward", "goal"}) ==
        "action x { outcome 0.5 { add a; reward -3; } outcome 0.5 { } }\n"
        "action y { outcome 1 { when {| a |} { reward 1; } } }\n"
        "reward 2 on x;\n"
        "reward -0.5 on x;\n"
        "reward 10 when {| b |};\n"
        "goal {| b |};\n");
  // (total-cost) is a cost: its increase is a negative reward; its (:init) value changes nothing.
  CHECK(lowered("(:requirements :action-costs) (:functions (total-cost) - number)"
                "(:predicates (a)) (:action x :effect (and (a) (increase (total-cost) 4)))",
                "(:init (= (total-cost) 0)) (:goal (a)) (:metric minimize (total-cost))",
                {"reward"}) == "reward -4 on x;\n");
}

TEST_CASE("statics and fluents: facts from (:init) and the initial state", "[ppddl][lowering]") {
  CHECK(lowered("(:constants home - place) (:types place)"
                "(:predicates (at ?p - place) (road ?a ?b - place) (sunny))"
                "(:action go :parameters (?a ?b - place)"
                " :precondition (and (at ?a) (road ?a ?b) (sunny))"
                " :effect (and (at ?b) (not (at ?a))))",
                "(:objects work - place) (:init (at home) (road home work) (sunny) (at home))"
                "(:goal (at work))",
                {"constants", "fluent", "static", "facts", "initial"}) ==
        "constants { home, work : place; }\n"
        "fluent at(place);\n"
        "static road(place, place);\n"
        "static sunny;\n"
        "facts { road(home, work); sunny; }\n"
        "initial { 1: at(home); }\n");
}

TEST_CASE("dead ends are terminal, unless an action without parameters is always allowed",
          "[ppddl][lowering]") {
  CHECK(lowered("(:predicates (a) (b)) (:action x :parameters (?o) :precondition (a) :effect (b))"
                "(:action y :precondition (not (a)) :effect (a))",
                "(:objects o1) (:init) (:goal (b))",
                {"terminal"}) == "terminal {| \\+ (b), \\+ ((a, object(X_o)) ; \\+ (a)) |};\n");
  CHECK(
      lowered("(:predicates (a) (b)) (:action x :effect (b))", "(:init) (:goal (b))", {"terminal"})
          .empty());
}

TEST_CASE("discount and horizon: the defaults, or LoweringSettings", "[ppddl][lowering]") {
  const std::string domain = "(:predicates (a)) (:action x :effect (a))";
  CHECK(lowered(domain, "(:init) (:goal (a))", {"discount", "horizon"}) ==
        "discount 0.95;\nhorizon 100;\n");
  LoweringSettings s;
  s.discount = 0.9;
  s.horizon = 40;
  CHECK(lowered(domain, "(:init) (:goal (a))", {"discount", "horizon"}, s) ==
        "discount 0.9;\nhorizon 40;\n");
  s.discount = 1.0;
  CHECK_THROWS_WITH(lowered(domain, "(:init) (:goal (a))", {}, s),
                    "LoweringSettings::discount must be in [0, 1), got 1");
  s.discount.reset();
  s.horizon = 0;
  CHECK_THROWS_WITH(lowered(domain, "(:init) (:goal (a))", {}, s),
                    "LoweringSettings::horizon must be at least 1");
}

TEST_CASE("generated nodes are located at the PPDDL constructs, in both files",
          "[ppddl][lowering]") {
  const std::string domain =
      "(define (domain d)\n"
      "  (:predicates (a ?x))\n"
      "  (:action x :parameters (?x)\n"
      "    :precondition (not (a ?x))\n"
      "    :effect (a ?x)))\n";
  const std::string problem =
      "(define (problem p) (:domain d)\n  (:objects o)\n  (:init)\n"
      "  (:goal (a o)))\n";
  const ast::File file = lower_text(domain, "d.pddl", problem, "p.pddl");
  const ast::Action* action = nullptr;
  const ast::Goal* goal = nullptr;
  const ast::Constants* constants = nullptr;
  for (const ast::Item& item : file.items) {
    if (const auto* a = std::get_if<ast::Action>(&item)) action = a;
    if (const auto* g = std::get_if<ast::Goal>(&item)) goal = g;
    if (const auto* c = std::get_if<ast::Constants>(&item)) constants = c;
  }
  REQUIRE(action);
  CHECK(action->location == ast::SourceLocation{"d.pddl", 3, 3});
  CHECK(action->name.location == ast::SourceLocation{"d.pddl", 3, 12});
  CHECK(action->parameters.at(0).variable.location == ast::SourceLocation{"d.pddl", 3, 27});
  REQUIRE(action->precondition);
  CHECK(action->precondition->start == ast::SourceLocation{"d.pddl", 4, 19});
  REQUIRE(action->guarded_precondition);
  CHECK(action->guarded_precondition->start == ast::SourceLocation{"d.pddl", 4, 19});
  const ast::Atom& add = action->outcomes.at(0).add.at(0);
  CHECK(add.location == ast::SourceLocation{"d.pddl", 5, 13});
  CHECK(add.arguments.at(0).location == ast::SourceLocation{"d.pddl", 5, 16});
  REQUIRE(goal);
  CHECK(goal->condition.start == ast::SourceLocation{"p.pddl", 4, 10});
  REQUIRE(constants);
  CHECK(constants->groups.at(0).items.at(0).location == ast::SourceLocation{"p.pddl", 2, 13});
}

TEST_CASE("with a problem file, its problems are chosen from, not the domain file's",
          "[ppddl][lowering]") {
  const std::string problem = "(define (problem other) (:domain switch) (:init) (:goal (on)))";
  const std::string text = render(lower_text(one_file, "both.pddl", problem, "other.pddl"));
  CHECK(text.find("initial { 1: ; }") != std::string::npos);
  LoweringSettings s;
  s.problem = "first";
  CHECK_THROWS_WITH(lower_text(one_file, "both.pddl", problem, "other.pddl", s),
                    "LoweringSettings::problem 'first' is no problem of other.pddl (its "
                    "problems: other)");
}
