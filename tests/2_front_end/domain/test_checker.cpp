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

namespace {

// The corridor whose `left` action has the outcome `body` instead of its own.
std::string corridor_left(const std::string& body) {
  return corridor_with("  outcome 1 { add at(N); del at(C); }", "  outcome 1 { " + body + " }");
}

}  // namespace

TEST_CASE("nested effects become an effect tree of the outcome", "[checker][effects]") {
  const domain::Domain d = check_text(corridor_left(
      "add at(N); reward -0.5; when {| N > 2 |} { del at(C); }\n"
      "forall (X : cell, Y : cell) { when {| next(X, Y) |} { add at(X); } }\n"
      "probabilistic { 0.25 { reward 2; } 0.5 { probabilistic { 1 { add at(1); } } } }"));
  using Kind = domain::EffectSchema::Kind;
  const domain::OutcomeSchema& o = d.actions.at(1).outcomes.at(0);
  REQUIRE(o.add.size() == 1);
  REQUIRE(o.effects.size() == 4);
  CHECK(o.effects[0].kind == Kind::reward);
  CHECK(o.effects[0].reward == -0.5);
  CHECK(o.effects[0].location.line == 20);
  const domain::EffectSchema& when = o.effects[1];
  CHECK(when.kind == Kind::when);
  CHECK(when.condition.text == " N > 2 ");
  REQUIRE(when.effects.size() == 1);
  CHECK(when.effects[0].kind == Kind::del);
  CHECK(when.effects[0].atoms.at(0).arguments.at(0).variable == "C");
  const domain::EffectSchema& forall = o.effects[2];
  CHECK(forall.kind == Kind::forall);
  REQUIRE(forall.variables.size() == 2);
  CHECK(forall.variables[0].name == "X");
  CHECK(forall.variables[1].type == *d.vocabulary->find_type("cell"));
  CHECK(forall.effects.at(0).effects.at(0).kind == Kind::add);
  const domain::EffectSchema& prob = o.effects[3];
  CHECK(prob.kind == Kind::probabilistic);
  REQUIRE(prob.branches.size() == 2);
  CHECK(prob.branches[0].probability == 0.25);
  CHECK(prob.branches[0].effects.at(0).reward == 2.0);
  CHECK(prob.branches[1]
            .effects.at(0)
            .branches.at(0)
            .effects.at(0)
            .atoms.at(0)
            .arguments.at(0)
            .constant == *d.vocabulary->find_constant("1"));
}

TEST_CASE("nested effects are checked where they are written", "[checker][effects]") {
  // Atoms: arity, role, and the types of forall variables.
  CHECK(error_of(corridor_left("when {| true |} { add at(N, C); }")) ==
        "20:37: wrong arity: 'at' takes 1 argument, given 2");
  CHECK(error_of(corridor_left("when {| true |} { add nearGoal; }")) ==
        "20:37: 'nearGoal' is a derived predicate; effects may add only fluents");
  std::string two_types = corridor_left("forall (O : other) { del at(O); }");
  two_types.replace(two_types.find("type cell;"), 10, "type cell; type other;");
  two_types.replace(two_types.find("1..5 : cell;"), 12, "1..5 : cell; o1 : other;");
  CHECK(error_of(two_types) ==
        "20:43: type mismatch: argument 1 of 'at' must be of type 'cell', but parameter O is of "
        "type 'other'");
  CHECK(error_of(corridor_left("forall (X : place) { del at(X); }")) ==
        "20:27: unknown type 'place'");
  // Forall variables: not a parameter, nor a variable of an enclosing forall; scoped to the block.
  CHECK(error_of(corridor_with("action left {", "action left(C : cell) {")
                     .replace(corridor_with("action left {", "action left(C : cell) {")
                                  .find("  outcome 1 { add at(N); del at(C); }"),
                              37, "  outcome 1 { forall (C : cell) { del at(C); } }")) ==
        "20:23: forall variable C is already a parameter of action 'left': give it another name");
  CHECK(error_of(corridor_left("forall (X : cell) { forall (Y : cell, X : cell) { } }")) ==
        "20:53: forall variable X is already a variable of this or an enclosing forall: give it "
        "another name");
  CHECK(error_of(corridor_left("forall (X : cell) { } forall (X : cell) { del at(X); }")) ==
        "no error");
  // Probabilities: each in [0, 1], at most 1 together (1e-9).
  CHECK(error_of(corridor_left("probabilistic { -0.5 { } }")) ==
        "20:31: branch probability -0.5 is not in [0, 1]");
  CHECK(error_of(corridor_left("probabilistic { 0.5 { } 0.5000001 { } }")) ==
        "20:15: branch probabilities of a probabilistic effect of action 'left' sum to 1.0000001, "
        "more than 1");
  CHECK(error_of(corridor_left("probabilistic { 0.1 { } 0.2 { } 0.7 { } }")) == "no error");
  CHECK(error_of(corridor_left("probabilistic { 0.3 { } }")) == "no error");
}

TEST_CASE("a tree built without the parser is bounded in depth too", "[checker][effects][limits]") {
  dsl::ast::File file = dsl::parse_text(corridor_left("add at(N);"), "corridor.rmdp");
  dsl::ast::Action* left = nullptr;
  for (auto& item : file.items)
    if (auto* a = std::get_if<dsl::ast::Action>(&item); a && a->name.name == "left") left = a;
  REQUIRE(left != nullptr);
  dsl::ast::Effect effect{dsl::ast::AddEffect{{"deep.rmdp", 1, 1}, {}}};
  for (std::size_t i = 0; i <= dsl::max_effect_nesting; ++i)
    effect =
        dsl::ast::Effect{dsl::ast::WhenEffect{{"deep.rmdp", i + 2, 1}, {"true", {}}, {effect}}};
  left->outcomes.at(0).effects.push_back(effect);
  try {
    domain::check(file);
    FAIL("no error");
  } catch (const domain::DomainError& e) {
    CHECK(e.message() == "effects nested deeper than 32");
    CHECK(e.location().line == 2);  // the innermost when, at depth 33
  }
}

namespace {

// The corridor with a number parameter in its probabilities and a count parameter in its range.
std::string with_parameters(const std::string& constants = "constants { 1..{n} : cell; }",
                            const std::string& right =
                                "outcome 1 - slip { add at(N); del at(C); "
                                "}\n  outcome slip { }") {
  std::string text =
      corridor_with("constants { 1..5 : cell; }",
                    "parameter n : count = 5;\nparameter slip : number = 0.2;\n" + constants);
  const std::string from = "outcome 0.8 { add at(N); del at(C); }\n  outcome 0.2 { }";
  return text.replace(text.find(from), from.size(), right);
}

domain::Domain check_task(const std::string& text, const domain::TaskAssignment& task) {
  return domain::check(dsl::parse_text(text, "corridor.rmdp"), task);
}

// The TaskParameterError of checking `text` for `task`, as "NAME=VALUE: PROBLEM".
std::string task_error_of(const std::string& text, const domain::TaskAssignment& task) {
  try {
    check_task(text, task);
  } catch (const domain::TaskParameterError& e) {
    return e.parameter() + "=" + e.value() + ": " + e.problem();
  }
  return "no error";
}

}  // namespace

TEST_CASE("number and count parameters take the task's values", "[checker][parameters]") {
  const domain::Domain d = check_text(with_parameters());
  CHECK(d.vocabulary->num_constants() == 5);
  REQUIRE(d.parameters.size() == 3);  // n, slip, goal: in declaration order
  CHECK(d.parameters[0].name == "n");
  CHECK(d.parameters[0].kind == domain::Parameter::Kind::count);
  CHECK(d.parameters[0].value == 5);
  CHECK(d.parameters[1].kind == domain::Parameter::Kind::number);
  CHECK(d.parameters[2].kind == domain::Parameter::Kind::constant);
  CHECK(d.actions[0].outcomes[0].probability == Approx(0.8));
  CHECK(d.actions[0].outcomes[1].probability == 0.2);
  const domain::Domain t = check_task(with_parameters(), {{"n", "8"}, {"slip", "0.5"}});
  CHECK(t.vocabulary->num_constants() == 8);
  CHECK(t.vocabulary->constant(7).name == "8");
  CHECK(t.parameters[1].value == 0.5);
  CHECK(t.actions[0].outcomes[0].probability == 0.5);
  // The last assignment of a name wins; zero-padded ranges pad to the first bound's width.
  const domain::Domain padded = check_task(
      with_parameters("constants { 1..5 : cell; c01..c{n} : cell; }"), {{"n", "3"}, {"n", "12"}});
  CHECK(padded.vocabulary->num_constants() == 17);
  CHECK(padded.vocabulary->constant(5).name == "c01");
  CHECK(padded.vocabulary->constant(16).name == "c12");
  CHECK(check_task(with_parameters("constants { 1..5 : cell; c1..c{n} : cell; }"), {{"n", "0"}})
            .vocabulary->num_constants() == 5);
}

TEST_CASE("errors of number and count parameters", "[checker][parameters][errors]") {
  CHECK(task_error_of(with_parameters(), {{"slip", "abc"}}) == "slip=abc: 'abc' is not a number");
  CHECK(task_error_of(with_parameters(), {{"n", "-1"}}) ==
        "n=-1: '-1' is not a count (an integer from 0 to 1000000)");
  CHECK(task_error_of(with_parameters(), {{"n", "1000001"}}) ==
        "n=1000001: '1000001' is not a count (an integer from 0 to 1000000)");
  CHECK(task_error_of(with_parameters(), {{"size", "3"}}) ==
        "size=3: the domain 'corridor' has no task parameter 'size' (its parameters: n, slip, "
        "goal)");
  // A probability out of [0, 1] is reported where it is used, naming the parameter.
  CHECK(task_error_of(with_parameters(), {{"slip", "1.5"}}) ==
        "slip=1.5: outcome probability 1 - slip is -0.5, not in [0, 1] (at corridor.rmdp:17:11)");
  std::string p_default = corridor_with("parameter goal : cell = 5;",
                                        "parameter goal : cell = 5; parameter p : number = 2;");
  p_default.replace(p_default.find("outcome 0.8"), 11, "outcome 1 - p");
  CHECK(error_of(p_default) ==
        "15:11: outcome probability 1 - p is -1, not in [0, 1] (p = 2, its default)");
  CHECK(error_of(with_parameters("constants { 1..{m} : cell; }")) ==
        "5:17: unknown count parameter 'm'");
  CHECK(error_of(with_parameters("constants { 1..{slip} : cell; }")) ==
        "5:17: 'slip' is a number parameter; a range's bound must be a count parameter");
  CHECK(error_of(with_parameters("constants { 1..5 : cell; }",
                                 "outcome 1 - sleep { add at(N); del at(C); }")) ==
        "17:11: unknown number parameter 'sleep'");
  CHECK(error_of(with_parameters("constants { 1..5 : cell; }",
                                 "outcome goal { add at(N); del at(C); }")) ==
        "17:11: 'goal' is a task parameter of a type, not a number parameter");
  CHECK(error_of(corridor_with("parameter goal : cell = 5;", "parameter p : number = c4;")) ==
        "8:24: the default of number parameter 'p' must be a number, got 'c4'");
  CHECK(error_of(corridor_with("parameter goal : cell = 5;", "parameter k : count = 1.5;")) ==
        "8:23: the default of count parameter 'k' must be an integer from 0 to 1000000, got "
        "'1.5'");
  CHECK(task_error_of(with_parameters("constants { 1..5 : cell; c01..c{n} : cell; }"),
                      {{"n", "100"}}) ==
        "n=100: the range 'c01..c{n}' pads its constants to 2 digits, but n = 100 has more");
}
