// Compiling nested effects (when, forall, probabilistic, reward inside an outcome): the models of
// small domains against transition probabilities and rewards worked out by hand, the same
// dynamics written with plain listed outcomes, and the task codec.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "task_dump.hpp"

using namespace rmdp;

namespace {

domain::Domain check_text(const std::string& text) {
  return domain::check(dsl::parse_text(text, "effects.rmdp"));
}

// next state's name, probability, reward
using Row = std::tuple<std::string, double, double>;

// Every transition of a model by state and action names: "state | action" -> rows sorted.
std::map<std::string, std::vector<Row>> transitions(const model::TabularRmdp& m) {
  std::map<std::string, std::vector<Row>> out;
  for (StateId s = 0; s < m.num_states(); ++s) {
    const auto allowed = m.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      std::vector<Row>& rows = out[m.state_name(s) + " | " + m.action_name(allowed[k])];
      for (const model::Outcome& o : m.outcomes(m.pair_begin(s) + k))
        rows.emplace_back(m.state_name(o.state), o.probability, o.reward);
      std::sort(rows.begin(), rows.end());
    }
  }
  return out;
}

// The rows of the one action allowed in the initial state (the only state with probability 1).
std::vector<Row> initial_rows(const model::TabularRmdp& m) {
  const auto b0 = m.initial_distribution();
  const auto s = static_cast<StateId>(std::max_element(b0.begin(), b0.end()) - b0.begin());
  REQUIRE(m.allowed_actions(s).size() == 1);
  std::vector<Row> rows;
  for (const model::Outcome& o : m.outcomes(m.pair_begin(s)))
    rows.emplace_back(m.state_name(o.state), o.probability, o.reward);
  std::sort(rows.begin(), rows.end());
  return rows;
}

model::TabularRmdp compile_text(const std::string& text) {
  return domain::compile(check_text(text)).model;
}

// A one-step domain: action `go` from the initial state `init` with the outcome body `effects`;
// every successor holds `done`, the goal.
std::string one_step(const std::string& init, const std::string& effects) {
  return "domain fx;\nfluent a, b, c, done;\naction go {\n  pre {| \\+ done |}\n  outcome 1 { add "
         "done; " +
         effects + " }\n}\ngoal {| done |};\ninitial { 1: " + init + "; }\n";
}

void check_rows(const std::vector<Row>& actual, const std::vector<Row>& expected) {
  REQUIRE(actual.size() == expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    INFO("row " << i << ": " << std::get<0>(actual[i]));
    CHECK(std::get<0>(actual[i]) == std::get<0>(expected[i]));
    CHECK(std::get<1>(actual[i]) == Approx(std::get<1>(expected[i])).margin(1e-12));
    CHECK(std::get<2>(actual[i]) == Approx(std::get<2>(expected[i])).margin(1e-12));
  }
}

}  // namespace

TEST_CASE("nested probabilistic effects multiply, with the rest to 1 doing nothing",
          "[compiler][effects]") {
  // 0.5 * 0.4: a, b; 0.5 * 0.6: a; 0.25: c with reward 2; the rest 0.25: nothing; reward -1 in all.
  const auto m = compile_text(one_step(
      "",
      "probabilistic { 0.5 { add a; probabilistic { 0.4 { add b; } } } 0.25 { add c; reward 2; } "
      "} reward -1;"));
  check_rows(initial_rows(m), {{"a ∧ b ∧ done", 0.2, -1.0},
                               {"a ∧ done", 0.3, -1.0},
                               {"c ∧ done", 0.25, 1.0},
                               {"done", 0.25, -1.0}});
}

TEST_CASE("independent probabilistic effects of one outcome combine as a product",
          "[compiler][effects]") {
  const auto m = compile_text(one_step(
      "", "probabilistic { 0.5 { add a; } } probabilistic { 0.3 { add b; } 0.7 { add c; } }"));
  check_rows(initial_rows(m), {{"a ∧ b ∧ done", 0.15, 0.0},
                               {"a ∧ c ∧ done", 0.35, 0.0},
                               {"b ∧ done", 0.15, 0.0},
                               {"c ∧ done", 0.35, 0.0}});
  // Listed outcomes around it: each outcome's probability scales its effects' distribution.
  const std::string two_outcomes =
      "domain fx;\nfluent a, b, done;\naction go {\n  pre {| \\+ done |}\n"
      "  outcome 0.4 { add done; probabilistic { 0.5 { add a; } } }\n"
      "  outcome 0.6 { add done, b; }\n}\ngoal {| done |};\ninitial { 1: ; }\n";
  check_rows(initial_rows(compile_text(two_outcomes)),
             {{"a ∧ done", 0.2, 0.0}, {"b ∧ done", 0.6, 0.0}, {"done", 0.2, 0.0}});
}

TEST_CASE("when conditions are read in the state before the action, and an add wins",
          "[compiler][effects]") {
  // `a` holds before: its when deletes it and adds b; `b` does not hold before, so the when on b
  // does nothing although the action adds b. `del a; add a;` in one outcome keeps a.
  check_rows(initial_rows(compile_text(
                 one_step("a", "when {| a |} { del a; add b; } when {| b |} { add c; }"))),
             {{"b ∧ done", 1.0, 0.0}});
  check_rows(initial_rows(compile_text(one_step("a", "when {| a |} { del a; } add a;"))),
             {{"a ∧ done", 1.0, 0.0}});
  check_rows(initial_rows(compile_text(one_step("a", "del a; when {| \\+ b |} { add a; }"))),
             {{"a ∧ done", 1.0, 0.0}});
  // A condition's own variables are local to it.
  check_rows(
      initial_rows(compile_text(one_step("a", "when {| member(X, [1, 2]), X > 1 |} { add c; }"))),
      {{"a ∧ c ∧ done", 1.0, 0.0}});
}

TEST_CASE("successors of the same state merge, paying their expected reward, and zero vanishes",
          "[compiler][effects]") {
  check_rows(initial_rows(compile_text(
                 one_step("", "probabilistic { 0.5 { add a; } 0.5 { add a; } 0 { add b; } }"))),
             {{"a ∧ done", 1.0, 0.0}});
  // The model holds one R(s, a, s'): 0.25 * 1 + 0.75 * 0, with R(s, a, s') of the action on top.
  check_rows(initial_rows(compile_text(one_step("", "probabilistic { 0.25 { reward 1; } }"))),
             {{"done", 1.0, 0.25}});
  check_rows(
      initial_rows(compile_text(one_step("", "probabilistic { 0.25 { reward 1; } } reward -2;") +
                                "reward 0.5 on go;")),
      {{"done", 1.0, -1.25}});
  // Branches summing to 1 in decimal leave no rest outcome.
  check_rows(initial_rows(compile_text(
                 one_step("", "probabilistic { 0.1 { add a; } 0.2 { add b; } 0.7 { add c; } }"))),
             {{"a ∧ done", 0.1, 0.0}, {"b ∧ done", 0.2, 0.0}, {"c ∧ done", 0.7, 0.0}});
}

namespace {

// Boxes on a line of cells: the robot moves with every box on its cell, with probability 0.8.
// `forall_when` says it with forall and when; otherwise with plain listed outcomes, each box's
// move chosen by the precondition (a box that stays is deleted and added again: the add wins).
std::string boxes(bool forall_when) {
  std::string text = R"(domain boxes;
type cell;
type box;
constants { c1..c4 : cell; b1..b3 : box; }
fluent at(cell), on(box, cell);
static next(cell, cell);
facts { next(c1, c2); next(c2, c3); next(c3, c4); next(c2, c1); next(c3, c2); next(c4, c3); }
)";
  if (forall_when)
    text += R"(action push(X : cell, Y : cell) {
  pre {| at(X), next(X, Y) |}
  outcome 1 {
    probabilistic { 0.8 {
      del at(X); add at(Y);
      forall (B : box) { when {| on(B, X) |} { del on(B, X); add on(B, Y); } }
    } }
  }
}
)";
  else
    text += R"(action push(X : cell, Y : cell) {
  pre {| at(X), next(X, Y),
         (on(b1, X) -> F1 = X, T1 = Y ; on(b1, F1), T1 = F1),
         (on(b2, X) -> F2 = X, T2 = Y ; on(b2, F2), T2 = F2),
         (on(b3, X) -> F3 = X, T3 = Y ; on(b3, F3), T3 = F3) |}
  outcome 0.8 {
    del at(X); add at(Y);
    del on(b1, F1), on(b2, F2), on(b3, F3); add on(b1, T1), on(b2, T2), on(b3, T3);
  }
  outcome 0.2 { }
}
)";
  text += R"(reward -1 on push;
goal {| on(b1, c4), on(b2, c4), on(b3, c4) |};
initial { 0.5: at(c1), on(b1, c1), on(b2, c2), on(b3, c3); 0.5: at(c2), on(b1, c2), on(b2, c2), on(b3, c1); }
)";
  return text;
}

}  // namespace

TEST_CASE("forall with when gives the model of the same dynamics in plain listed outcomes",
          "[compiler][effects]") {
  const auto with_effects = compile_text(boxes(true));
  const auto plain = compile_text(boxes(false));
  REQUIRE(with_effects.num_states() == plain.num_states());
  CHECK(with_effects.num_states() >= 10);
  CHECK(with_effects.num_transitions() == plain.num_transitions());
  const auto a = transitions(with_effects), b = transitions(plain);
  REQUIRE(a.size() == b.size());
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
    INFO(i->first);
    REQUIRE(i->first == j->first);
    REQUIRE(i->second.size() == j->second.size());
    for (std::size_t r = 0; r < i->second.size(); ++r) {
      CHECK(std::get<0>(i->second[r]) == std::get<0>(j->second[r]));
      CHECK(std::abs(std::get<1>(i->second[r]) - std::get<1>(j->second[r])) <= 1e-12);
      CHECK(std::abs(std::get<2>(i->second[r]) - std::get<2>(j->second[r])) <= 1e-12);
    }
  }
  // By hand: from at(c1) with b1 on c1, push(c1, c2) takes b1 along; b2 and b3 stay.
  const auto rows = a.at("at(c1) ∧ on(b1,c1) ∧ on(b2,c2) ∧ on(b3,c3) | push(c1,c2)");
  check_rows(rows, {{"at(c1) ∧ on(b1,c1) ∧ on(b2,c2) ∧ on(b3,c3)", 0.2, -1.0},
                    {"at(c2) ∧ on(b1,c2) ∧ on(b2,c2) ∧ on(b3,c3)", 0.8, -1.0}});
}

TEST_CASE("forall ranges over the constants of a type and its subtypes", "[compiler][effects]") {
  const std::string text = R"(domain sub;
type thing;
type gadget < thing;
constants { t1 : thing; g1, g2 : gadget; }
fluent mark(thing), done;
action go {
  pre {| \+ done |}
  outcome 1 { add done; forall (T : thing) { when {| T \== g1 |} { add mark(T); } } }
}
goal {| done |};
initial { 1: ; }
)";
  check_rows(initial_rows(compile_text(text)), {{"mark(t1) ∧ mark(g2) ∧ done", 1.0, 0.0}});
}

TEST_CASE("when conditions see the effect variables the precondition binds",
          "[compiler][effects]") {
  const std::string text = R"(domain ev;
type cell;
constants { c1..c3 : cell; }
fluent at(cell), lit(cell);
static next(cell, cell);
facts { next(c1, c2); next(c2, c3); }
action step {
  pre {| at(X), next(X, Y) |}
  outcome 1 { del at(X); add at(Y); when {| \+ lit(Y) |} { add lit(Y); reward 1; } }
}
goal {| at(c3) |};
initial { 1: at(c1), lit(c3); }
)";
  const auto t = transitions(compile_text(text));
  check_rows(t.at("at(c1) ∧ lit(c3) | step"), {{"at(c2) ∧ lit(c2) ∧ lit(c3)", 1.0, 1.0}});
  check_rows(t.at("at(c2) ∧ lit(c2) ∧ lit(c3) | step"), {{"at(c3) ∧ lit(c2) ∧ lit(c3)", 1.0, 0.0}});
}

TEST_CASE("a domain with nested effects survives the task codec", "[domain][codec][effects]") {
  const domain::Domain d = check_text(boxes(true));
  const domain::CompiledTask t = domain::compile(d);
  const domain::DomainTask back = domain::decode(domain::encode(d, t));
  const std::string dumped = test::dump(d);
  CHECK(dumped.find("effect 5") != std::string::npos);  // the probabilistic node is in the dump
  CHECK(test::dump(back.domain) == dumped);
  CHECK(test::dump(back.task) == test::dump(t));
  // And compiles to the same model again.
  CHECK(test::dump(domain::compile(back.domain)) == test::dump(t));
}

TEST_CASE("errors in a when condition name its place in the .rmdp file", "[compiler][effects]") {
  const auto error = [](const std::string& effects) {
    try {
      compile_text(one_step("", effects));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Line 5 of one_step's text holds the outcome.
  CHECK_THAT(error("when {| a, ( |} { add b; }"), Catch::Contains("effects.rmdp:5:"));
  CHECK_THAT(error("when {| nowhere(1) |} { add b; }"),
             Catch::Contains("effects.rmdp:5:") && Catch::Contains("nowhere"));
  // The conditions of one action are one clause: each keeps its own line and column.
  const std::string two_lines =
      "domain fx;\nfluent a, b, done;\naction go {\n  pre {| \\+ done |}\n  outcome 1 { add done;\n"
      "    when {| a |} { add b; }\n    when {| b, ( |} { add a; } }\n}\ngoal {| done |};\n"
      "initial { 1: ; }\n";
  try {
    compile_text(two_lines);
    FAIL("no error");
  } catch (const std::exception& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("effects.rmdp:7:18: error: Syntax error"));
  }
}

TEST_CASE("the example of docs/dsl.md has the outcomes the page gives", "[compiler][effects]") {
  const std::string text = R"(domain boxes;
type cell;
type box;
constants { c1..c3 : cell; b1, b2 : box; }
fluent at(cell), on(box, cell), wet(box), wet_floor(cell), slipped;
static next(cell, cell);
facts { next(c1, c2); next(c2, c3); }
action carry(X: cell, Y: cell) {
  pre {| at(X), next(X, Y) |};
  outcome 1 {
    reward -1;
    probabilistic {
      0.8 {
        del at(X); add at(Y);
        forall (B: box) {
          when {| on(B, X) |} {
            del on(B, X); add on(B, Y);
            when {| wet_floor(Y) |} { probabilistic { 0.5 { add wet(B); } } }
          }
        }
      }
      0.2 { add slipped; reward -2; }
    }
  }
}
goal {| on(b1, c3), on(b2, c3) |};
initial { 1: at(c1), on(b1, c1), on(b2, c1), wet_floor(c2); }
)";
  const std::string moved = "at(c2) ∧ on(b1,c2) ∧ on(b2,c2)";
  check_rows(initial_rows(compile_text(text)),
             {{"at(c1) ∧ on(b1,c1) ∧ on(b2,c1) ∧ wet_floor(c2) ∧ slipped", 0.2, -3.0},
              {moved + " ∧ wet(b1) ∧ wet(b2) ∧ wet_floor(c2)", 0.2, -1.0},
              {moved + " ∧ wet(b1) ∧ wet_floor(c2)", 0.2, -1.0},
              {moved + " ∧ wet(b2) ∧ wet_floor(c2)", 0.2, -1.0},
              {moved + " ∧ wet_floor(c2)", 0.2, -1.0}});
}

TEST_CASE("an effect variable that the precondition leaves unbound is an error with effects too",
          "[compiler][effects][errors]") {
  const std::string text = R"(domain ub;
type cell;
constants { c1, c2 : cell; }
fluent at(cell), seen(cell);
action look {
  pre {| at(X) |}
  outcome 1 { when {| at(X) |} { add seen(Z); } }
}
goal {| seen(c1) |};
initial { 1: at(c1); }
)";
  try {
    compile_text(text);
    FAIL("no error");
  } catch (const domain::DomainError& e) {
    CHECK(e.location().line == 5);
    CHECK_THAT(e.message(), Catch::Contains("variable Z of look is not bound by the precondition"));
  }
}
