// The PPDDL front end end to end: texts and files in, the lowered DSL tree out (its shape as
// text, see render.hpp), for plain STRIPS with typing and a top-level probabilistic effect.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "render.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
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
        "terminal {| \\+ ((on_table(a), on_table(b))), \\+ ((block(X_b), block(X_from), "
        "(on(X_b, X_from), clear(X_b)))) |};\n"
        "initial { 1: on(a, b), on_table(b), clear(a); }\n"
        "discount 0.95;\n"
        "horizon 100;\n");
}
