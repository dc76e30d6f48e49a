#include <catch2/catch.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/reachability.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "support/domain_text.hpp"
#include "task_dump.hpp"

using namespace rmdp;
using Catch::Matchers::Contains;
using rmdp::test::corridor_with;

namespace {

domain::CompiledTask compile_text(const std::string& text, const domain::TaskAssignment& task = {},
                                  const domain::CompileOptions& options = {}) {
  return domain::compile(domain::check(dsl::parse_text(text, "corridor.rmdp")), task, options);
}

std::string compile_error(const std::string& text, const domain::TaskAssignment& task = {},
                          const domain::CompileOptions& options = {}) {
  try {
    compile_text(text, task, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the corridor compiles to its 5 states and their transitions", "[compiler]") {
  const domain::CompiledTask task = compile_text(test::corridor_domain());
  const model::TabularRmdp& m = task.model;
  REQUIRE(m.num_states() == 5);
  CHECK(m.num_actions() == 2);
  CHECK(task.statistics.constraint_checks == 5);
  CHECK(task.parameters == std::vector<std::pair<std::string, std::string>>{{"goal", "5"}});
  std::size_t goals = 0;
  for (rmdp::StateId s = 0; s < m.num_states(); ++s) {
    goals += m.is_goal(s);
    if (m.is_goal(s)) {
      CHECK(m.state_name(s) == "at(5) ∧ nearGoal");
      CHECK(m.state_reward(s) == 1.0);
      CHECK(m.initial_distribution()[s] == 0.0);
    } else {
      CHECK(m.initial_distribution()[s] == Approx(0.25));
    }
  }
  CHECK(goals == 1);
  // at(1): only `right`, which stays with probability 0.2 (outcomes merged into one row).
  const rmdp::StateId first = 0;
  CHECK(m.state_name(first) == "at(1)");
  REQUIRE(m.allowed_actions(first).size() == 1);
  CHECK(m.action_name(m.allowed_actions(first)[0]) == "right");
  const auto out = m.outcomes(m.pair_begin(first));
  REQUIRE(out.size() == 2);
  CHECK(out[0].probability == Approx(0.2));
  CHECK(out[1].probability == Approx(0.8));
}

TEST_CASE("a task parameter selects another member of the family", "[compiler]") {
  const domain::CompiledTask task = compile_text(test::corridor_domain(), {{"goal", "3"}});
  CHECK(task.parameters[0].second == "3");
  std::size_t near = 0;
  for (rmdp::StateId s = 0; s < task.model.num_states(); ++s)
    near += task.model.state_description(s).size() == 2;  // at(c) ∧ nearGoal
  CHECK(near == 3);                                       // cells 2, 3, 4
  // Goal 3 in the middle: cells 4 and 5 are reachable only from b0, all 5 cells are states.
  CHECK(task.model.num_states() == 5);
}

TEST_CASE("an unknown or ill-typed task parameter is an error", "[compiler][errors]") {
  CHECK(compile_error(test::corridor_domain(), {{"gaol", "3"}}) ==
        "task parameter 'gaol' = '3': the domain 'corridor' has no task parameter 'gaol' (its "
        "parameters: goal)");
  CHECK(compile_error(test::corridor_domain(), {{"goal", "x"}}) ==
        "task parameter 'goal' = 'x': 'x' is not a constant of type 'cell'");
  // Every assignment is checked, also one that a later assignment of the name overrides.
  CHECK_THAT(compile_error(test::corridor_domain(), {{"goal", "x"}, {"goal", "3"}}),
             Contains("'x' is not a constant"));
  CHECK(
      compile_text(test::corridor_domain(), {{"goal", "2"}, {"goal", "3"}}).parameters[0].second ==
      "3");
  try {
    compile_text(test::corridor_domain(), {{"goal", "x"}});
    FAIL("no error");
  } catch (const domain::TaskParameterError& e) {
    CHECK(e.parameter() == "goal");
    CHECK(e.value() == "x");
    CHECK(e.problem() == "'x' is not a constant of type 'cell'");
  }
}

TEST_CASE("an integrity constraint catches a broken effect with the state", "[compiler][errors]") {
  // `right` forgets to delete at(C): the agent would be in two cells.
  const std::string broken =
      corridor_with("outcome 0.8 { add at(N); del at(C); }", "outcome 0.8 { add at(N); }");
  const std::string message = compile_error(broken);
  CHECK_THAT(message, Contains("corridor.rmdp:12:1: error: integrity constraint 'one_place' is "
                               "violated in the reachable state at(1) ∧ at(2)"));
}

TEST_CASE("a Prolog syntax error names the .rmdp line", "[compiler][errors]") {
  const std::string bad =
      corridor_with("nearGoal :- at(C), param(goal, G), D is abs(C - G), D =< 1.",
                    "nearGoal :- at(C), param(goal, G), D is abs(C - G), D =< 1\nfoo(.");
  const std::string message = compile_error(bad);
  // The clause starts on line 10 of the .rmdp file and misses its final period there.
  CHECK_THAT(message, Contains("corridor.rmdp:10:60: error: Syntax error: Operator expected"));
}

TEST_CASE("the sandbox rejects shell, file and consult calls in clauses", "[compiler][errors]") {
  for (const std::string call :
       {"shell('ls')", "open('/etc/passwd', read, _S)", "consult('/tmp/x.pl')"}) {
    INFO(call);
    const std::string message =
        compile_error(corridor_with("|}\nconstraint", "evil :- " + call + ".\n|}\nconstraint"));
    CHECK_THAT(message, Contains("corridor.rmdp:11"));
    CHECK_THAT(message, Contains("not allowed") || Contains("sandbox") || Contains("unsafe"));
  }
}

TEST_CASE("a non-terminating rule is stopped by the time limit and the engine stays usable",
          "[compiler][errors]") {
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(300);
  const std::string looping =
      corridor_with("nearGoal :- at(C), param(goal, G), D is abs(C - G), D =< 1.",
                    "nearGoal :- loop(0).\nloop(X) :- Y is X + 1, loop(Y).");
  const std::string message = compile_error(looping, {}, options);
  CHECK_THAT(message, Contains("time limit"));
  CHECK_THAT(message, Contains("corridor.rmdp"));
  CHECK(compile_text(test::corridor_domain()).model.num_states() == 5);
}

TEST_CASE("an empty reachable state space is an error", "[compiler][errors]") {
  const std::string empty =
      corridor_with("where {| cell(C), \\+ param(goal, C) |}", "where {| cell(C), C > 9 |}");
  CHECK_THAT(compile_error(empty), Contains("corridor.rmdp:24:1: error: the reachable state space "
                                            "is empty: no state satisfies the initial condition"));
}

TEST_CASE("a precondition that leaves an effect variable unbound is an error",
          "[compiler][errors]") {
  const std::string unbound = corridor_with("pre {| at(C), next(N, C) |}", "pre {| at(C) |}");
  CHECK_THAT(compile_error(unbound),
             Contains("variable N of left is not bound by the precondition"));
}

TEST_CASE("computed outcomes come from a knowledge-base rule", "[compiler]") {
  const std::string computed = corridor_with(
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcome 1 { add at(N); del at(C); }\n}",
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcomes {| member(Prob-Add, [0.5-[at(N)], "
      "0.5-[at(C)]]), Del = [at(C)] |}\n}");
  const model::TabularRmdp m = compile_text(computed).model;
  CHECK(m.num_states() == 5);
  const rmdp::StateId s = 1;  // at(2)
  CHECK(m.state_name(s) == "at(2)");
  const rmdp::ActionId left = m.action_name(0) == "left" ? 0 : 1;
  REQUIRE(m.action_name(left) == "left");
  const std::size_t pair = m.pair_index(s, left);
  REQUIRE(m.outcomes(pair).size() == 2);
  CHECK(m.outcomes(pair)[0].probability == Approx(0.5));
}

TEST_CASE("the reachability report finds dead ends", "[compiler][reachability]") {
  const domain::ReachabilityReport ok =
      domain::analyse_reachability(compile_text(test::corridor_domain()).model);
  CHECK(ok.states == 5);
  CHECK(ok.goal_states == 1);
  CHECK(ok.reach_goal == 5);
  CHECK(ok.dead_ends.empty());
  CHECK(ok.initial_states == 4);  // b0 is uniform over the four non-goal cells
  CHECK(ok.initial_reach_goal == 4);
  // Without `right`'s success the goal is never reached: it is not even a reachable state.
  const std::string stuck =
      corridor_with("outcome 0.8 { add at(N); del at(C); }\n  outcome 0.2 { }", "outcome 1 { }");
  const domain::ReachabilityReport bad = domain::analyse_reachability(compile_text(stuck).model);
  CHECK(bad.states == 4);
  CHECK(bad.goal_states == 0);
  CHECK(bad.reach_goal == 0);
  CHECK(bad.dead_ends.size() == 4);
  CHECK(bad.initial_states == 4);
  CHECK(bad.initial_reach_goal == 0);  // no episode ever reaches a goal
}

TEST_CASE("repeated computed outcomes add up", "[compiler]") {
  const std::string repeated = corridor_with(
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcome 1 { add at(N); del at(C); }\n}",
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcomes {| member(Prob, [0.5, 0.5]), Add = "
      "[], Del = [] |}\n}");
  const model::TabularRmdp m = compile_text(repeated).model;
  const rmdp::ActionId left = m.action_name(0) == "left" ? 0 : 1;
  const auto out = m.outcomes(m.pair_index(1, left));
  REQUIRE(out.size() == 1);  // two solutions, one self-loop of probability 1
  CHECK(out[0].probability == Approx(1.0));
}

TEST_CASE("computed outcomes whose probabilities do not sum to 1 are an error",
          "[compiler][errors]") {
  const std::string short_of_one = corridor_with(
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcome 1 { add at(N); del at(C); }\n}",
      "action left {\n  pre {| at(C), next(N, C) |}\n  outcomes {| member(Prob-Add, [0.5-[at(N)], "
      "0.4-[at(C)]]), Del = [at(C)] |}\n}");
  CHECK_THAT(compile_error(short_of_one), Contains("the outcome probabilities of left") &&
                                              Contains("sum to 0.9") && Contains("expected 1"));
}

TEST_CASE("errors name the user's construct and its place, never a generated predicate",
          "[compiler][errors][messages]") {
  // The generated predicates are named '$rmdp_...', the knowledge-base module rmdp_N.
  const auto internal = [](const std::string& message) {
    return message.find("rmdp_") != std::string::npos;
  };
  domain::CompileOptions quick;
  quick.time_limit = std::chrono::milliseconds(300);
  SECTION("a sandbox refusal in a precondition") {
    const std::string message = compile_error(
        corridor_with("pre {| at(C), next(N, C) |}", "pre {| at(C), next(N, C), shell(ls) |}"));
    CHECK_THAT(
        message,
        Contains("corridor.rmdp:19: error: the precondition of action 'left': calls shell/1"));
    CHECK_FALSE(internal(message));
  }
  SECTION("a time limit in the second constraint points at that constraint") {
    const std::string message =
        compile_error(corridor_with("constraint one_place {| at(X), at(Y), X \\== Y |}",
                                    "constraint one_place {| at(X), at(Y), X \\== Y |}\nconstraint "
                                    "spin {| at(3), repeat, fail |}"),
                      {}, quick);
    CHECK(message ==
          "corridor.rmdp:13: error: time limit of 0.3 s exceeded in state at(3) while running "
          "constraint 'spin' (corridor.rmdp:13)");
  }
  SECTION("a time limit in the initial condition") {
    const std::string message =
        compile_error(corridor_with("where {| cell(C), \\+ param(goal, C) |}",
                                    "where {| cell(C), repeat, fail |}"),
                      {}, quick);
    CHECK_THAT(message, Contains("time limit of 0.3 s exceeded in the initial condition"));
    CHECK_FALSE(internal(message));
  }
  SECTION("a runtime error in the goal") {
    const std::string message = compile_error(
        corridor_with("goal {| at(C), param(goal, C) |}", "goal {| at(C), C > foo |}"));
    CHECK_THAT(message, Contains("corridor.rmdp:23") && Contains("the goal"));
    CHECK_FALSE(internal(message));
  }
  SECTION("a syntax error on a goal's first line has the column of the .rmdp file") {
    const std::string message = compile_error(
        corridor_with("pre {| at(C), next(C, N) |}", "pre {| at(C), next(C, N) foo |}"));
    CHECK_THAT(message, Contains("corridor.rmdp:14:28: error: Syntax error: Operator expected"));
  }
  SECTION("a syntax error in computed outcomes has their line, lines after the precondition") {
    const std::string computed =
        "domain d;\ntype t;\nconstants { a : t; }\nfluent f(t);\naction go(X: t) {\n  pre {| true "
        "|}\n\n"
        "  outcomes {| X = a, Prob = 1, Add = [f(X)],\n     Del = [], foo bar |}\n}\ngoal {| f(a) "
        "|};\ninitial { 1: ; }\n";
    CHECK_THAT(compile_error(computed), Catch::StartsWith("corridor.rmdp:9:") &&
                                            Contains("Syntax error: Operator expected"));
  }
  SECTION("a derived predicate without rules") {
    CHECK(compile_error(corridor_with("derived nearGoal;", "derived nearGoal, far;")) ==
          "corridor.rmdp:5:19: error: derived predicate 'far' has no rule in the knowledge base "
          "(write its rules in a kb block or "
          "file)");
  }
  SECTION("a precondition that binds an effect variable to a non-constant") {
    const std::string message =
        compile_error(corridor_with("pre {| at(C), next(C, N) |}", "pre {| at(C), N is C + 10 |}"));
    CHECK(message ==
          "corridor.rmdp:13:1: error: the precondition of action 'right' gives '11', which is not "
          "a constant of the "
          "domain (in state at(1))");
  }
  SECTION("a reachable state that is not a goal and allows no action") {
    const std::string message = compile_error(
        corridor_with("pre {| at(C), next(N, C) |}", "pre {| at(C), next(N, C), C < 3 |}")
            .replace(std::string(test::corridor_domain()).find("pre {| at(C), next(C, N) |}"), 27,
                     "pre {| at(C), next(C, N), C < 3 |}"));
    CHECK(message ==
          "corridor.rmdp:23:8: error: the reachable state at(3) is not a goal, and no action is "
          "allowed in it (no "
          "precondition holds there): make it a goal, declare it `terminal`, or allow an action in "
          "it");
  }
}

namespace {

// n independent switches, each switched on by its own action: 2^n states, n 2^(n-1) transitions.
std::string switches(int n) {
  return "domain switches;\ntype sw;\nconstants { s1..s" + std::to_string(n) +
         " : sw; }\nfluent on(sw);\n"
         "action flip(S: sw) {\n  pre {| \\+ on(S) |};\n  outcome 1 { add on(S); }\n}\n"
         "goal {| \\+ (sw(S), \\+ on(S)) |};\ninitial { 1: ; }\n";
}

}  // namespace

TEST_CASE("the search stops at max_states, with the memory the states need", "[compiler][limits]") {
  domain::CompileOptions options;
  options.max_states = 1000;
  const std::string message = compile_error(switches(12), {}, options);
  CHECK_THAT(
      message,
      Catch::StartsWith(
          "corridor.rmdp:1:1: error: more than 1000 reachable states (CompileOptions::max_states); "
          "the states found need about "));
  options.max_states = 4096;
  CHECK(compile_text(switches(12), {}, options).model.num_states() == 4096);
  CHECK(domain::CompileOptions{}.max_states == 1'000'000);
}

TEST_CASE("the search stops early when its memory would exceed the budget", "[compiler][limits]") {
  // 2^14 states with 7 atoms on average and 114,688 transitions: a compilation and the encoded
  // task a confined child sends peak 20.9 MB above the start (rmdp_compile_memory_bench --file);
  // the model says 21.0 MB.
  const std::uint64_t needed = domain::CompileMemoryModel::estimate(16384, 16384 * 7, 114688);
  CHECK(needed > 19'000'000);
  CHECK(needed < 23'000'000);
  domain::CompileOptions options;
  options.memory_budget = std::uint64_t{8} << 20;
  std::size_t reports = 0;
  options.progress = [&](const domain::CompileProgress&) { ++reports; };
  const std::string message = compile_error(switches(14), {}, options);
  CHECK_THAT(
      message,
      Catch::StartsWith("corridor.rmdp:1:1: error: compiling needs more memory than the budget of "
                        "8.0 MiB (CompileOptions::memory_budget): after ") &&
          Contains(" states found, about ") && Contains(" per state)"));
  options.memory_budget = std::uint64_t{64} << 20;
  CHECK(compile_text(switches(14), {}, options).model.num_states() == 16384);
  CHECK(domain::CompileOptions{}.memory_budget == std::uint64_t{4} << 30);
}

TEST_CASE("progress is reported during a long search", "[compiler][progress]") {
  domain::CompileOptions options;
  options.progress_interval = std::chrono::milliseconds(0);  // at every check: every 256 states
  std::vector<domain::CompileProgress> reports;
  options.progress = [&](const domain::CompileProgress& p) { reports.push_back(p); };
  const domain::CompiledTask task = compile_text(switches(11), {}, options);
  REQUIRE(task.model.num_states() == 2048);
  REQUIRE(reports.size() == 8);  // after 256, 512, ..., 2048 expanded states
  for (std::size_t i = 0; i < reports.size(); ++i) {
    CHECK(reports[i].states_expanded == 256 * (i + 1));
    CHECK(reports[i].states_found >= reports[i].states_expanded);
    CHECK(reports[i].estimated_bytes > 0);
    if (i > 0) CHECK(reports[i].transitions > reports[i - 1].transitions);
  }
  CHECK(reports.back().transitions == 11 * 1024);
}

namespace {

// The numbers of "corridor.rmdp: compilation stopped on request after E states expanded, F
// found", or {0, 0}.
std::pair<std::size_t, std::size_t> stopped_at(const std::string& message) {
  const std::string head = "corridor.rmdp: compilation stopped on request after ";
  const auto middle = message.find(" states expanded, ");
  if (message.rfind(head, 0) != 0 || middle == std::string::npos || message.size() < 6 ||
      message.compare(message.size() - 6, 6, " found") != 0)
    return {0, 0};
  const std::size_t found_at = middle + std::string(" states expanded, ").size();
  return {std::stoul(message.substr(head.size(), middle - head.size())),
          std::stoul(message.substr(found_at, message.size() - 6 - found_at))};
}

}  // namespace

TEST_CASE("CompileOptions::stop ends the search between batches with rmdp::Stopped",
          "[compiler][stop]") {
  const domain::Domain d = domain::check(dsl::parse_text(switches(15), "corridor.rmdp"));
  for (const std::size_t threads : {std::size_t{1}, std::size_t{2}}) {
    INFO("threads = " << threads);
    domain::CompileOptions options;
    options.threads = threads;
    std::size_t calls = 0;
    options.stop = [&] { return ++calls == 6; };
    std::string message;
    try {
      (void)domain::compile(d, {}, options);
      FAIL("the compilation was not stopped");
    } catch (const domain::DomainError& e) {
      FAIL("a stop is not a domain error: " << e.what());
    } catch (const Stopped& e) {
      message = e.what();
    }
    INFO(message);
    CHECK(calls == 6);  // not asked again once it said stop
    const auto [expanded, found] = stopped_at(message);
    // Six batches of at most 256 states, out of 2^15.
    CHECK(expanded >= 6);
    CHECK(expanded <= 6 * 256);
    CHECK(found > expanded);
    CHECK(found < 32768);
  }
}

TEST_CASE("a stop that never asks to stop changes nothing, and one that throws ends the search",
          "[compiler][stop]") {
  const domain::Domain d = domain::check(dsl::parse_text(switches(15), "corridor.rmdp"));
  for (const std::size_t threads : {std::size_t{1}, std::size_t{2}}) {
    INFO("threads = " << threads);
    domain::CompileOptions options;
    options.threads = threads;
    const std::string plain = test::dump(domain::compile(d, {}, options));
    std::size_t calls = 0;
    options.stop = [&] {
      ++calls;
      return false;
    };
    CHECK(test::dump(domain::compile(d, {}, options)) == plain);
    CHECK(calls >= 32768 / 256);  // between batches of at most 256 states, all the way
    calls = 0;
    options.stop = [&]() -> bool {
      if (++calls == 3) throw std::runtime_error("KeyboardInterrupt");
      return false;
    };
    CHECK_THROWS_WITH(domain::compile(d, {}, options), "KeyboardInterrupt");
    CHECK(calls == 3);
  }
}

TEST_CASE("a predicate with too many ground atoms is an error at its declaration",
          "[compiler][limits]") {
  const std::string big =
      "domain big;\ntype n;\nconstants { 1..70000 : n; }\nfluent f(n, n);\n"
      "action go(X: n) {\n  pre {| X == 1 |};\n  outcome 1 { add f(X, X); }\n}\n"
      "goal {| f(1, 1) |};\ninitial { 1: ; }\n";
  CHECK_THAT(
      compile_error(big),
      Catch::StartsWith("corridor.rmdp:4:8: error: the Herbrand base of 'f' exceeds 2^32 atoms"));
}

namespace {

// The corridor of docs/dsl.md: n cells (a count parameter), moves right that slip (a number).
const char* const slippery = R"(domain slippery;
type cell;
parameter n : count = 4;
parameter slip : number = 0.25;
parameter step_cost : number = -0.1;
constants { c1..c{n} : cell; }
fluent at(cell);
action right;
kb {|
succ_cell(A, B) :- param(n, N), between(2, N, J), I is J - 1,
                   atom_concat(c, I, A), atom_concat(c, J, B).
|}
action right {
  pre {| at(C), succ_cell(C, D) |}
  outcome 1 - slip { add at(D); del at(C); }
  outcome slip { }
}
reward step_cost when {| \+ at(c1) |};
reward 1 when {| param(slip, S), S > 0.2, at(c2) |};
goal {| param(n, N), atom_concat(c, N, Last), at(Last) |};
initial { 1: at(c1); }
)";

// Checked and compiled for the same task, as load_task does.
domain::CompiledTask compile_task(const std::string& text, const domain::TaskAssignment& task) {
  return domain::compile(domain::check(dsl::parse_text(text, "slippery.rmdp"), task), task);
}

// The state whose description is at(cell).
rmdp::StateId state_at(const model::TabularRmdp& m, const std::string& cell) {
  for (rmdp::StateId s = 0; s < m.num_states(); ++s)
    if (m.state_name(s) == "at(" + cell + ")") return s;
  throw std::logic_error("no state at(" + cell + ")");
}

// The probability of the move from at(from) to at(to).
double move_probability(const domain::CompiledTask& t, const std::string& from,
                        const std::string& to) {
  const model::TabularRmdp& m = t.model;
  const rmdp::StateId s = state_at(m, from), s2 = state_at(m, to);
  double p = 0.0;
  for (std::size_t k = 0; k < m.allowed_actions(s).size(); ++k)
    for (const auto& o : m.outcomes(m.pair_begin(s) + k))
      if (o.state == s2) p += o.probability;
  return p;
}

}  // namespace

TEST_CASE("a number parameter sets outcome probabilities and rewards exactly",
          "[compiler][parameters]") {
  const domain::CompiledTask by_default = compile_task(slippery, {});
  CHECK(move_probability(by_default, "c1", "c2") == 0.75);
  CHECK(move_probability(by_default, "c1", "c1") == 0.25);
  const domain::CompiledTask slip = compile_task(slippery, {{"slip", "0.1"}});
  CHECK(move_probability(slip, "c1", "c2") == 1.0 - 0.1);
  CHECK(move_probability(slip, "c2", "c2") == 0.1);
  // Prolog sees the value as a float: param(slip, 0.1), and by default 0.25 > 0.2.
  CHECK(slip.parameters == std::vector<std::pair<std::string, std::string>>{
                               {"n", "4"}, {"slip", "0.1"}, {"step_cost", "-0.1"}});
  const auto reward_of = [](const domain::CompiledTask& t, const std::string& cell) {
    return t.model.state_reward(state_at(t.model, cell));
  };
  CHECK(reward_of(by_default, "c2") == Approx(1.0 - 0.1));
  CHECK(reward_of(slip, "c2") == -0.1);
  CHECK(reward_of(compile_task(slippery, {{"step_cost", "-2"}}), "c3") == -2.0);
  // A sure move: slip = 0 leaves one outcome (a zero-probability outcome vanishes).
  CHECK(move_probability(compile_task(slippery, {{"slip", "0"}}), "c1", "c2") == 1.0);
}

TEST_CASE("a count parameter sets the number of constants and of states",
          "[compiler][parameters]") {
  // n cells, one state per cell the agent can be in: at(c1) .. at(cn), all reachable.
  CHECK(compile_task(slippery, {}).model.num_states() == 4);
  const domain::CompiledTask six = compile_task(slippery, {{"n", "6"}});
  CHECK(six.model.num_states() == 6);
  CHECK(six.model.vocabulary().num_constants() == 6);
  CHECK(six.parameters.front() == std::pair<std::string, std::string>{"n", "6"});
  CHECK(compile_task(slippery, {{"n", "1"}}).model.num_states() == 1);  // c1 is the goal
}

TEST_CASE("compile refuses a number or count the domain was not checked with",
          "[compiler][parameters][errors]") {
  const domain::Domain d = domain::check(dsl::parse_text(slippery, "slippery.rmdp"));
  CHECK_THROWS_WITH(domain::compile(d, {{"n", "6"}}),
                    "task parameter 'n' = '6': the domain was checked with n = 4; check it for "
                    "this task (domain::check(file, task) or load_domain(path, task))");
  CHECK_THROWS_WITH(domain::compile(d, {{"slip", "x"}}),
                    "task parameter 'slip' = 'x': 'x' is not a number");
  CHECK_NOTHROW(domain::compile(d, {{"slip", "0.25"}, {"n", "4"}}));  // the same values
}
