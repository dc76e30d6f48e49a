// The PPDDL front end end to end: texts and files in, the lowered DSL tree out (its shape as
// text, see render.hpp), for plain STRIPS with typing and a top-level probabilistic effect.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "render.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/dsl/printer.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

namespace fs = std::filesystem;
using rmdp::ppddl::lower_text;
using rmdp::test::ppddl::render;
namespace ast = rmdp::dsl::ast;

namespace {

const char* const blocks_domain = R"(; a stochastic blocks world
(define (domain Blocks)
  (:requirements :strips :typing :probabilistic-effects)
  (:types block)
  (:predicates (on ?x - block ?y - block) (on-table ?x - block) (clear ?x - block))
  (:action pick-up-from
    :parameters (?b - block ?from - block)
    :precondition (and (on ?b ?from) (clear ?b))
    :effect (probabilistic 0.75 (and (on-table ?b) (clear ?from) (not (on ?b ?from))))))
)";

const char* const blocks_problem = R"(
(define (problem two) (:domain blocks)
  (:objects A B - block)
  (:init (on a b) (On-Table b) (clear a))
  (:goal (and (on-table A) (on-table b))))
)";

}  // namespace

TEST_CASE("a STRIPS domain with typing and a top-level probabilistic effect", "[ppddl]") {
  const ast::File file = lower_text(blocks_domain, "d.pddl", blocks_problem, "p.pddl");
  CHECK(file.path == "d.pddl");
  CHECK(render(file) ==
        "domain blocks;\n"
        "type object;\n"
        "type block < object;\n"
        "constants { a, b : block; }\n"
        "fluent on(block, block);\n"
        "fluent on_table(block);\n"
        "fluent clear(block);\n"
        "action pick_up_from(X_b : block, X_from : block) { pre {| (on(X_b, X_from), "
        "clear(X_b)) |} outcome 0.75 { add on_table(X_b), clear(X_from); del on(X_b, X_from); } "
        "outcome 0.25 { } }\n"
        "goal {| (on_table(a), on_table(b)) |};\n"
        "terminal {| \\+ ((on_table(a), on_table(b))), \\+ ((on(X_b, X_from), block(X_b), "
        "block(X_from), clear(X_b))) |};\n"
        "initial { 1: on(a, b), on_table(b), clear(a); }\n"
        "discount 0.95;\n"
        "horizon 100;\n");
}

TEST_CASE("the lowered tree has a DSL text that parses back to it", "[ppddl]") {
  // What `rmdp translate` relies on: dsl::print of a lowered tree is a .rmdp text whose tree is
  // the lowered one (locations aside), for every construct the lowering generates.
  const char* const domain = R"(
(define (domain all)
  (:requirements :adl :probabilistic-effects :rewards)
  (:types vehicle place - object car - vehicle)
  (:constants home - place)
  (:predicates (at ?v - vehicle ?p - place) (road ?a ?b - place) (flag) (near ?x - (either vehicle place)))
  (:action go
    :parameters (?v - vehicle ?a ?b - place)
    :precondition (and (at ?v ?a) (or (road ?a ?b) (road ?b ?a)) (not (= ?a ?b))
                       (exists (?c - car) (not (at ?c ?b))) (forall (?p - place) (imply (flag) (road ?p ?p))))
    :effect (and (increase (reward) 1) (not (at ?v ?a))
                 (when (flag) (and (decrease (reward) 2) (not (flag))))
                 (forall (?p - place) (when (road ?p ?b) (flag)))
                 (probabilistic 0.5 (at ?v ?b) 1/4 (probabilistic 0.5 (flag)))))
  (:action wait :parameters (?x - (either place vehicle)) :effect (probabilistic 0.9 (near ?x))))
(define (problem p) (:domain all)
  (:objects c - car v - vehicle work - place)
  (:init (at v home) (road home work))
  (:goal (at v work)) (:goal-reward 5))
)";
  const ast::File lowered = lower_text(domain, "all.pddl", "", "");
  const std::string text = rmdp::dsl::print(lowered);
  INFO(text);
  CHECK(render(rmdp::dsl::parse_text(text, "all.rmdp")) == render(lowered));
}

TEST_CASE("PPDDL names that are DSL keywords print and parse back", "[ppddl]") {
  const char* const domain = R"(
(define (domain keywords)
  (:types type)
  (:predicates (add ?x - type) (del ?x - type) (reward) (outcome) (pre) (goal)
               (probabilistic-x) (initial ?x - type ?y - type))
  (:action forall-x :parameters (?on - type)
    :precondition (and (add ?on) (not (del ?on)))
    :effect (and (del ?on) (reward) (outcome) (pre) (goal)
                 (probabilistic 0.5 (initial ?on uniform)))))
(define (problem p) (:domain keywords)
  (:objects on uniform where - type)
  (:init (add on) (add where))
  (:goal (goal)))
)";
  const ast::File lowered = lower_text(domain, "k.pddl", "", "");
  const std::string text = rmdp::dsl::print(lowered);
  INFO(text);
  CHECK(render(rmdp::dsl::parse_text(text, "k.rmdp")) == render(lowered));
}

TEST_CASE("several supertypes and either types print and parse back", "[ppddl]") {
  const char* const domain = R"(
(define (domain kinds)
  (:types vehicle place - object car - (either vehicle place) boat - vehicle boat - place)
  (:predicates (near ?x - (either car place)) (floats ?b - boat))
  (:action wait :parameters (?x - (either car place)) :effect (near ?x)))
(define (problem p) (:domain kinds) (:objects c - car b - boat) (:init) (:goal (near c)))
)";
  const ast::File lowered = lower_text(domain, "kinds.pddl", "", "");
  const std::string text = rmdp::dsl::print(lowered);
  INFO(text);
  CHECK(render(rmdp::dsl::parse_text(text, "kinds.rmdp")) == render(lowered));
  CHECK(text.find("type car < vehicle, place, either_car_place;") != std::string::npos);
  CHECK(text.find("type boat < vehicle, place;") != std::string::npos);
}

TEST_CASE("load reads a domain file and a problem file, locations in each", "[ppddl]") {
  const fs::path folder = fs::temp_directory_path() / "rmdp_test_ppddl_load";
  fs::create_directories(folder);
  std::ofstream(folder / "domain.pddl") << blocks_domain;
  std::ofstream(folder / "problem.pddl") << blocks_problem;
  const ast::File file = rmdp::ppddl::load(folder / "domain.pddl", folder / "problem.pddl");
  CHECK(file.path == (folder / "domain.pddl").string());
  CHECK(render(file) == render(lower_text(blocks_domain, "d.pddl", blocks_problem, "p.pddl")));
  bool goal_in_problem = false;
  for (const ast::Item& item : file.items)
    if (const auto* g = std::get_if<ast::Goal>(&item))
      goal_in_problem = g->location.file == (folder / "problem.pddl").string();
  CHECK(goal_in_problem);
  std::ofstream(folder / "empty.pddl").flush();
  CHECK_THROWS_WITH(
      rmdp::ppddl::load(folder / "domain.pddl", folder / "empty.pddl"),
      "file \"" + (folder / "empty.pddl").string() + "\" is empty: it holds no problem");
  fs::remove_all(folder);
}
