#include <catch2/catch.hpp>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
using rmdp::test::corridor_with;

namespace {

domain::Domain check_text(const std::string& text) {
  return domain::check(dsl::parse_text(text, "corridor.rmdp"));
}

// The bare message and line:column of the DomainError that checking `text` raises.
std::string error_of(const std::string& text) {
  try {
    check_text(text);
  } catch (const domain::DomainError& e) {
    return std::to_string(e.location().line) + ":" + std::to_string(e.location().column) + ": " +
           e.message();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the corridor domain checks", "[checker]") {
  const domain::Domain d = check_text(test::corridor_domain());
  CHECK(d.name == "corridor");
  CHECK(d.vocabulary->num_constants() == 5);
  CHECK(d.fluents().size() == 1);
  CHECK(d.derived().size() == 1);
  CHECK(d.statics.size() == 1);
  CHECK(d.facts.size() == 4);
  CHECK(d.actions.size() == 2);
  CHECK(d.actions[0].outcomes.size() == 2);
  CHECK(d.constraints.size() == 1);
  CHECK(d.parameters.size() == 1);
  CHECK(d.discount == 0.9);
  CHECK(d.horizon == 50);
  // Default: every state predicate is observed.
  CHECK(d.observed[*d.vocabulary->find_predicate("at")]);
  CHECK(d.observed[*d.vocabulary->find_predicate("nearGoal")]);
}

TEST_CASE("semantic errors name the line, the column and the problem", "[checker]") {
  CHECK(error_of(corridor_with("fluent at(cell);", "fluent at(cel);")) ==
        "4:11: unknown type 'cel'");
  CHECK(error_of(corridor_with("facts { next(1, 2);", "facts { next(1, 9);")) ==
        "7:17: unknown constant '9'");
  CHECK(error_of(corridor_with("facts { next(1, 2);", "facts { nxt(1, 2);")) ==
        "7:9: unknown predicate 'nxt'");
  CHECK(error_of(corridor_with("facts { next(1, 2);", "facts { next(1);")) ==
        "7:9: wrong arity: 'next' takes 2 arguments, given 1");
  CHECK(error_of(corridor_with("outcome 1 { add at(N); del at(C); }",
                               "outcome 1 { add at(N, C); del at(C); }")) ==
        "20:19: wrong arity: 'at' takes 1 argument, given 2");
  CHECK(error_of(corridor_with("type cell;", "type cell; type room; constants { r1 : room; }")
                     .replace(std::string(
                                  corridor_with("type cell;",
                                                "type cell; type room; constants { r1 : room; }"))
                                  .find("next(1, 2)"),
                              10, "next(1, r1)")) ==
        "7:17: type mismatch: argument 2 of 'next' must be of type 'cell', but 'r1' is of type "
        "'room'");
  CHECK(error_of(corridor_with("derived nearGoal;", "derived nearGoal, at;")) ==
        "5:19: duplicate name 'at': already declared as a predicate at corridor.rmdp:4:8");
  CHECK(error_of(corridor_with("outcome 0.2 { }", "outcome 0.1 { }")) ==
        "13:1: outcome probabilities of action 'right' sum to 0.9, expected 1");
  CHECK(error_of(corridor_with("outcome 0.8 {", "outcome 1.8 {")) ==
        "15:11: outcome probability 1.8 is not in [0, 1]");
  CHECK(error_of(corridor_with("outcome 0.8 { add at(N);", "outcome 0.8 { add nearGoal;")) ==
        "15:21: 'nearGoal' is a derived predicate; effects may add only fluents");
  CHECK(error_of(corridor_with("discount 0.9;", "discount 1.0;")) ==
        "25:10: discount 1.0 is not in [0, 1)");
  CHECK(error_of(corridor_with("horizon 50;", "horizon 0;")) ==
        "26:1: horizon 0 must be at least 1");
  CHECK(error_of(corridor_with("parameter goal : cell = 5;", "parameter goal : cell = 7;")) ==
        "8:25: unknown constant '7'");
  CHECK(error_of(corridor_with("goal {| at(C), param(goal, C) |};", "")) ==
        "1:1: the domain has no goal: add `goal {| ... |};`");
  CHECK(error_of(corridor_with("type cell;", "type cell < place;")) ==
        "2:13: unknown type 'place'");
  CHECK(error_of(corridor_with("type cell;", "type cell < room; type room < cell;")) ==
        "2:13: the supertypes of 'cell' form a cycle");
  CHECK(error_of(std::string(test::corridor_domain()) + "observe next;\n") ==
        "27:9: 'next' is not a state predicate (only fluents and derived predicates can be "
        "observed)");
}

TEST_CASE("types may be declared after their subtypes", "[checker]") {
  const domain::Domain d =
      check_text(corridor_with("type cell;", "type cell < place; type place;"));
  CHECK(d.vocabulary->is_subtype(*d.vocabulary->find_type("cell"),
                                 *d.vocabulary->find_type("place")));
}

TEST_CASE("a domain holds at most 1,000,000 constants", "[checker][limits]") {
  // Three ranges, each under the range limit, exceed the domain's limit at the third.
  const std::string many = corridor_with("constants { 1..5 : cell; }",
                                         "constants { 1..5 : cell; c1..c400000 : cell;\n"
                                         "  d1..d400000 : cell;\n  e1..e400000 : cell; }");
  CHECK(error_of(many) == "5:3: more than 1000000 constants in the domain");
  CHECK(error_of(corridor_with("constants { 1..5 : cell; }",
                               "constants { 1..5 : cell; c1..c400000 : cell; }")) == "no error");
}
