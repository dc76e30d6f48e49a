// `terminal {| G |}`: reachable states where G holds (and that are not goals) end the episode;
// the compiler does not expand them, the model marks them, the codec carries them.

#include <catch2/catch.hpp>

#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/reachability.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "task_dump.hpp"

using namespace rmdp;

namespace {

// The example of docs/dsl.md's "Terminal" section: three drives are needed to reach cell 3 and
// each spends one unit of fuel, so the goal is entered with fuel f0 or not at all.
const char* fuel_domain() {
  return R"(domain fuel;

type cell;
type level;
constants { 0..3 : cell; f0, f1, f2, f3 : level; }

fluent at(cell), fuel(level);
static next(cell, cell), less(level, level);
facts { next(0, 1); next(1, 2); next(2, 3); less(f1, f0); less(f2, f1); less(f3, f2); }

action drive {
  pre {| at(C), next(C, N), fuel(F), less(F, G) |};
  outcome 0.8 { add at(N), fuel(G); del at(C), fuel(F); }
  outcome 0.2 { add fuel(G); del fuel(F); }     // stuck in traffic, fuel spent
}

reward 10 when {| at(3) |};
reward -1 on drive;
goal {| at(3) |};
terminal {| fuel(f0) |};                         // out of fuel before the goal
initial { 1: at(0), fuel(f3); }
)";
}

domain::Domain check_text(const std::string& text) {
  return domain::check(dsl::parse_text(text, "fuel.rmdp"));
}

}  // namespace

TEST_CASE("the parser and checker read terminal conditions", "[checker][terminal]") {
  const domain::Domain d = check_text(fuel_domain());
  REQUIRE(d.terminals.size() == 1);
  CHECK(d.terminals[0].text == " fuel(f0) ");
  CHECK(d.terminals[0].start.line == 20);
  // Several are allowed: a state is terminal when one holds.
  std::string two = fuel_domain();
  two += "terminal {| at(2), fuel(f1) |};\n";
  CHECK(check_text(two).terminals.size() == 2);
}

TEST_CASE("terminal states are absorbing, marked, and not goals", "[compiler][terminal]") {
  const domain::CompiledTask task = domain::compile(check_text(fuel_domain()));
  const model::TabularRmdp& m = task.model;
  // (cell, fuel) with fuel = f3 - drives and cell <= drives: 1 + 2 + 3 + 4 states.
  REQUIRE(m.num_states() == 10);
  std::size_t goals = 0, terminal = 0;
  for (StateId s = 0; s < m.num_states(); ++s) {
    INFO(m.state_name(s));
    const bool out_of_fuel = m.state_name(s).find("fuel(f0)") != std::string::npos;
    const bool at_goal = m.state_name(s).find("at(3)") != std::string::npos;
    CHECK(m.is_goal(s) == at_goal);
    CHECK(m.is_terminal(s) == (out_of_fuel || at_goal));
    goals += m.is_goal(s);
    terminal += m.is_terminal(s) && !m.is_goal(s);
    if (m.is_terminal(s)) CHECK(m.allowed_actions(s).empty());
  }
  CHECK(goals == 1);     // at(3) ∧ fuel(f0): a goal stays a goal
  CHECK(terminal == 3);  // at(0), at(1), at(2) with fuel(f0)
  const domain::ReachabilityReport reach = domain::analyse_reachability(m);
  CHECK(reach.terminal_states == 3);
  CHECK(reach.goal_states == 1);
  // The terminal states cannot reach the goal, nor can at(0) with f1 or f2 and at(1) with f1.
  CHECK(reach.dead_ends.size() == 6);
  CHECK(reach.initial_reach_goal == 1);
}

TEST_CASE("without the terminal condition the dead ends are an error", "[compiler][terminal]") {
  std::string text = fuel_domain();
  text.erase(text.find("terminal {|"), std::string("terminal {| fuel(f0) |};").size());
  CHECK_THROWS_WITH(domain::compile(check_text(text)),
                    Catch::Matchers::Contains("is not a goal, and no action is allowed in it") &&
                        Catch::Matchers::Contains("declare it `terminal`"));
}

TEST_CASE("terminal states and action reward patterns survive encode and decode",
          "[domain][codec][terminal]") {
  std::string text = fuel_domain();
  text += "reward 2 on drive when {| at(1) |};\n";
  const domain::Domain d = check_text(text);
  const domain::CompiledTask t = domain::compile(d);
  const domain::DomainTask back = domain::decode(domain::encode(d, t));
  CHECK(test::dump(back.domain) == test::dump(d));
  CHECK(test::dump(back.task) == test::dump(t));
  CHECK(back.task.model.data().terminal == t.model.data().terminal);
  CHECK(back.domain.terminals.size() == 1);
  REQUIRE(back.domain.action_rewards.size() == 2);
  CHECK(back.domain.action_rewards[1].condition->text == " at(1) ");
}
