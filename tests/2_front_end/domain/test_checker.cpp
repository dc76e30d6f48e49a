#include <catch2/catch.hpp>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "support/domain_text.hpp"
#include "support/golden_files.hpp"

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

TEST_CASE("every diagnostic of diagnostics/<case>.input is diagnostics/<case>.expect",
          "[checker][diagnostics]") {
  // Each case is a variant of the corridor domain (support/domain_text.hpp) loaded as the command
  // line does; the expected text is what() of the DomainError: file:line:column: error: message,
  // the source line and a caret.
  test::check_golden_files(
      std::filesystem::path(RMDP_SOURCE_DIR) / "tests/2_front_end/domain/diagnostics",
      [](const std::filesystem::path& input) {
        try {
          domain::load_domain(input.string());
        } catch (const Error& e) {
          return std::string(e.what()) + "\n";
        }
        return std::string("no error\n");
      });
}

TEST_CASE("types may be declared after their subtypes", "[checker]") {
  const domain::Domain d =
      check_text(corridor_with("type cell;", "type cell < place; type place;"));
  CHECK(d.vocabulary->is_subtype(*d.vocabulary->find_type("cell"),
                                 *d.vocabulary->find_type("place")));
}

TEST_CASE("a type may have several supertypes, declared in any order", "[checker]") {
  // sub < cell, level where level comes last: a constant of sub is a cell and a level.
  const std::string text =
      corridor_with("type cell;\nconstants { 1..5 : cell; }",
                    "type sub < cell, level; type cell < place; type place; type level < place;\n"
                    "constants { 1..5 : cell; s1 : sub; l1 : level; }\nstatic on_level(level);\n"
                    "facts { on_level(s1); on_level(l1); }");
  const domain::Domain d = check_text(text);
  const model::Vocabulary& v = *d.vocabulary;
  const TypeId sub = *v.find_type("sub"), cell = *v.find_type("cell"),
               level = *v.find_type("level"), place = *v.find_type("place");
  CHECK(v.type(sub).supertypes == std::vector<TypeId>{cell, level});
  CHECK(v.is_subtype(sub, place));
  const auto cells = v.constants_of(cell), levels = v.constants_of(level);
  CHECK(cells.size() == 6);                  // 1..5 and s1
  CHECK(levels.size() == 2);                 // s1 and l1
  CHECK(v.constants_of(place).size() == 7);  // s1 once
  // Types are added once all their supertypes exist: place, cell, level, then sub.
  CHECK(place == 0);
  CHECK(sub == 3);
  std::string wrong = text;
  wrong.replace(wrong.find("on_level(l1)"), 12, "on_level(1)");
  CHECK(error_of(wrong) ==
        "5:32: type mismatch: argument 1 of 'on_level' must be of type "
        "'level', but '1' is of type 'cell'");
}

TEST_CASE("errors in a list of supertypes", "[checker]") {
  CHECK(error_of(corridor_with("type cell;", "type cell < room, place; type room;")) ==
        "2:19: unknown type 'place'");
  CHECK(error_of(corridor_with("type cell;", "type cell < room, room; type room;")) ==
        "2:19: 'room' is listed twice as a supertype of 'cell'");
  // The cycle is reported at a type on it, not at a type that only leads to it.
  CHECK(
      error_of(corridor_with("type cell;", "type cell < a, b; type a; type b < c; type c < b;")) ==
      "2:36: the supertypes of 'b' form a cycle");
  CHECK(error_of(corridor_with("type cell;", "type cell < a; type a < b, cell; type b;")) ==
        "2:13: the supertypes of 'cell' form a cycle");
  // An unknown name is reported even when a cycle would be found first.
  CHECK(error_of(corridor_with("type cell;", "type cell < a; type a < cell; type x < y;")) ==
        "2:40: unknown type 'y'");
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
