// `reward v on pattern [when {| G |}]`: the pattern's constants and variables select ground
// actions, the condition is read in the state before the action with the pattern's variables
// bound, and R(s, a, s') adds up the rewards that apply (hand-computed for a three-cell line).

#include <catch2/catch.hpp>

#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "task_dump.hpp"

using namespace rmdp;

namespace {

// `flag` is false only in the initial state: a condition read after the action would never see
// it false.
const char* line_domain() {
  return R"(domain line;
type cell;
constants { c1, c2, c3 : cell; }
fluent at(cell), flag;
static adj(cell, cell);
facts { adj(c1, c2); adj(c2, c1); adj(c2, c3); adj(c3, c2); }
action move(X : cell, Y : cell) {
  pre {| at(X), adj(X, Y) |}
  outcome 1 { add at(Y), flag; del at(X); }
}
reward -1 on move;
reward -0.5 on move(c2, Y);
reward 10 on move(X, Y) when {| \+ flag, Y == c2 |};
reward 0.25 on move(_, c1);
reward 100 on move when {| at(c1), flag |};
goal {| at(c3) |};
initial { 1: at(c1); }
discount 0.9;
)";
}

domain::CompiledTask compile_text(const std::string& text) {
  return domain::compile(domain::check(dsl::parse_text(text, "line.rmdp")));
}

// R(s, a, s') of the only outcome of `action` in the state named `state`.
double reward_of(const model::TabularRmdp& m, const std::string& state, const std::string& action) {
  for (StateId s = 0; s < m.num_states(); ++s) {
    if (m.state_name(s) != state) continue;
    const auto allowed = m.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k)
      if (m.action_name(allowed[k]) == action) {
        const auto out = m.outcomes(m.pair_begin(s) + k);
        REQUIRE(out.size() == 1);
        return out[0].reward;
      }
  }
  FAIL("no action " << action << " in state " << state);
  return 0.0;
}

std::string check_error(const std::string& text) {
  try {
    domain::check(dsl::parse_text(text, "line.rmdp"));
  } catch (const domain::DomainError& e) {
    return e.message();
  }
  return "no error";
}

std::string line_with(const std::string& from, const std::string& to) {
  std::string text = line_domain();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the parser reads reward patterns with and without a condition", "[dsl][rewards]") {
  const dsl::ast::File file = dsl::parse_text(line_domain(), "line.rmdp");
  std::vector<const dsl::ast::Reward*> rewards;
  for (const auto& item : file.items)
    if (const auto* r = std::get_if<dsl::ast::Reward>(&item)) rewards.push_back(r);
  REQUIRE(rewards.size() == 5);
  REQUIRE(rewards[0]->action);
  CHECK(rewards[0]->action->arguments.empty());
  CHECK_FALSE(rewards[0]->condition);
  REQUIRE(rewards[1]->action->arguments.size() == 2);
  CHECK(rewards[1]->action->arguments[0].text == "c2");
  CHECK_FALSE(rewards[1]->action->arguments[0].is_variable());
  CHECK(rewards[1]->action->arguments[1].is_variable());
  REQUIRE(rewards[2]->condition);
  CHECK(rewards[2]->condition->text == R"( \+ flag, Y == c2 )");
  CHECK(rewards[2]->action->predicate.name == "move");
  CHECK(rewards[4]->action->arguments.empty());
  CHECK(rewards[4]->condition);
}

TEST_CASE("action rewards follow their pattern and their condition in the state before",
          "[compiler][rewards]") {
  const model::TabularRmdp& m = compile_text(line_domain()).model;
  REQUIRE(m.num_states() == 4);
  // -1 for every move; +10 for the first move into c2 (flag false before it, true after).
  CHECK(reward_of(m, "at(c1)", "move(c1,c2)") == Approx(9.0));
  // From c2: -1 - 0.5, and +0.25 into c1 (`_` matches any constant).
  CHECK(reward_of(m, "at(c2) ∧ flag", "move(c2,c1)") == Approx(-1.25));
  CHECK(reward_of(m, "at(c2) ∧ flag", "move(c2,c3)") == Approx(-1.5));
  // The pattern without arguments and a state condition: every move from c1 once flag holds.
  CHECK(reward_of(m, "at(c1) ∧ flag", "move(c1,c2)") == Approx(99.0));
}

TEST_CASE("a repeated pattern variable matches one constant", "[compiler][rewards]") {
  const std::string text =
      line_with("facts { adj(c1, c2);", "facts { adj(c1, c1); adj(c1, c2);") +
      "reward 1000 on move(Z, Z);\nreward 5000 on move(Z, Z) when {| at(Z) |};\n";
  const model::TabularRmdp& m = compile_text(text).model;
  CHECK(reward_of(m, "at(c1)", "move(c1,c1)") == Approx(-1.0 + 0.25 + 6000.0));
  CHECK(reward_of(m, "at(c1)", "move(c1,c2)") == Approx(9.0));
}

TEST_CASE("reward patterns are checked against the action's signature", "[checker][rewards]") {
  CHECK(check_error(line_with("reward -1 on move;", "reward -1 on move(c1);")) ==
        "wrong arity: 'move' takes 2 arguments, given 1");
  CHECK(check_error(line_with("reward -1 on move;", "reward -1 on move(c1, c9);")) ==
        "unknown constant 'c9'");
  CHECK(check_error(line_with("reward -1 on move;", "reward -1 on at(c1);")) ==
        "'at' is not an action predicate");
  const std::string typed = line_with("constants { c1, c2, c3 : cell; }",
                                      "type box;\nconstants { c1, c2, c3 : cell; b1 : box; }");
  std::string bad_constant = typed;
  bad_constant.replace(bad_constant.find("reward -1 on move;"), 18, "reward -1 on move(b1, Y);");
  CHECK(check_error(bad_constant) ==
        "type mismatch: argument 1 of 'move' must be of type 'cell', but 'b1' is of type 'box'");
  std::string two_types = typed;
  two_types.replace(two_types.find("fluent at(cell), flag;"), 22,
                    "fluent at(cell), flag, in(box);\n"
                    "action put(B : box, C : cell) { outcome 1 { add in(B); } }");
  two_types += "reward 1 on put(X, X);\n";
  CHECK(check_error(two_types) ==
        "type mismatch: variable X is argument 1 of 'put', of type 'box', and argument 2, of "
        "type 'cell'");
}

TEST_CASE("reward patterns and conditions survive encode and decode", "[domain][codec][rewards]") {
  const domain::Domain d = domain::check(dsl::parse_text(line_domain(), "line.rmdp"));
  const domain::CompiledTask t = domain::compile(d);
  const domain::DomainTask back = domain::decode(domain::encode(d, t));
  CHECK(test::dump(back.domain) == test::dump(d));
  CHECK(test::dump(back.task) == test::dump(t));
  REQUIRE(back.domain.action_rewards.size() == 5);
  CHECK(back.domain.action_rewards[1].arguments.size() == 2);
  CHECK(back.domain.action_rewards[1].arguments[1].variable == "Y");
  CHECK(back.domain.action_rewards[2].condition->text == R"( \+ flag, Y == c2 )");
}
