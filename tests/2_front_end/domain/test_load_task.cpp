// load_task: one call from a domain file to its compiled task, confined (the default) or in this
// process, with the task's parameters and the compile limits taken from TaskSettings; settings it
// cannot use are refused by name before the file is read.
//
// The confined call needs a process that has not started Prolog, so every in-process call here
// runs in a plain forked child and hands back a canonical dump of what it got. A stop callback
// ends the compile with rmdp::Stopped either way.

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

#include "plain_child.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/load_task.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "support/domain_text.hpp"
#include "task_dump.hpp"

using namespace rmdp;

namespace {

std::string dump(const domain::CompiledFile& f) {
  return test::dump(f.domain) + test::dump(f.task);
}

domain::TaskSettings in_process() {
  domain::TaskSettings s;
  s.confined = false;
  return s;
}

std::string setting_refused(const domain::TaskSettings& settings) {
  try {
    domain::load_task("/nonexistent/never-read.rmdp", settings);
  } catch (const SettingsError& e) {
    return e.setting() + " " + e.problem();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("load_task gives the same domain and task confined and in-process", "[load_task]") {
  const auto path = test::write_domain("load-task-same", test::corridor_domain()).string();
  domain::TaskSettings settings;
  settings.parameters = {{"goal", "4"}, {"goal", "3"}};  // the last value of a name wins
  const domain::CompiledFile confined = domain::load_task(path, settings);
  CHECK_FALSE(kb::Engine::prolog_initialised());  // confined: this process never started Prolog
  REQUIRE(confined.task.parameters.size() == 1);
  CHECK(confined.task.parameters.front() == std::pair<std::string, std::string>("goal", "3"));
  CHECK(confined.task.model.num_states() == 5);
  CHECK(confined.compile_seconds > 0.0);

  const std::string unconfined = test::in_plain_child([&] {
    domain::TaskSettings s = settings;
    s.confined = false;
    const domain::CompiledFile f = domain::load_task(path, s);
    const bool started = kb::Engine::prolog_initialised();
    return (started ? "" : "Prolog not started ") + dump(f);
  });
  CHECK(unconfined == dump(confined));
  // Another goal is another task.
  CHECK(test::in_plain_child([&] { return dump(domain::load_task(path, in_process())); }) !=
        dump(confined));
}

TEST_CASE("load_task applies the compile limits of its settings", "[load_task]") {
  const auto path = test::write_domain("load-task-limits", test::corridor_domain()).string();
  domain::TaskSettings settings;
  settings.compile.max_states = 2;
  try {
    domain::load_task(path, settings);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK_THAT(e.what(), Catch::Contains("CompileOptions::max_states"));
  }
  const std::string out = test::in_plain_child([&] {
    domain::TaskSettings s = in_process();
    s.compile.max_states = 2;
    return dump(domain::load_task(path, s));
  });
  CHECK_THAT(out,
             Catch::StartsWith("exception: ") && Catch::Contains("CompileOptions::max_states"));
}

TEST_CASE("load_task reports a bad parameter and a missing file as the library does",
          "[load_task]") {
  const auto path = test::write_domain("load-task-errors", test::corridor_domain()).string();
  domain::TaskSettings settings;
  settings.parameters = {{"goal", "9"}};
  CHECK_THROWS_AS(domain::load_task(path, settings), domain::TaskParameterError);
  const std::string missing =
      (std::filesystem::temp_directory_path() / "rmdp-test-load-task-none.rmdp").string();
  CHECK_THROWS_AS(domain::load_task(missing), Error);
  const std::string out = test::in_plain_child([&] {
    try {
      domain::load_task(missing, in_process());
    } catch (const Error& e) {
      return std::string("rmdp::Error ") + e.what();
    }
    return std::string("no error");
  });
  CHECK_THAT(out, Catch::StartsWith("rmdp::Error ") && Catch::Contains(missing));
}

TEST_CASE("load_task refuses settings it cannot use, by name, before reading the file",
          "[load_task]") {
  domain::TaskSettings s;
  s.compile.time_limit = std::chrono::milliseconds(0);
  CHECK(setting_refused(s) == "CompileOptions::time_limit must be positive, got 0 ms");
  s = {};
  s.compile.max_states = 0;
  CHECK(setting_refused(s) == "CompileOptions::max_states must be at least 1, got 0");
  s = {};
  s.compile.progress = [](const domain::CompileProgress&) {};
  s.compile.progress_interval = std::chrono::milliseconds(-1);
  CHECK(setting_refused(s) == "CompileOptions::progress_interval must be positive, got -1 ms");
  s = {};
  s.confinement.confinement.memory_limit_bytes = 1000;
  CHECK(setting_refused(s) ==
        "confinement::Settings::memory_limit_bytes must be at least 64 MiB (67108864 bytes), got "
        "1000");
  s = {};
  s.confinement.confinement.wall_clock_limit = std::chrono::milliseconds(0);
  CHECK(setting_refused(s) == "confinement::Settings::wall_clock_limit must be positive, got 0 ms");
  // In-process, the confinement's settings are not used.
  s.confined = false;
  s.confinement.confinement.memory_limit_bytes = 1000;
  CHECK_NOTHROW(domain::validate(s));
}

TEST_CASE("load_task refuses PPDDL inputs for a .rmdp file and out of range, by name",
          "[load_task][ppddl]") {
  domain::TaskSettings s;
  s.ppddl.problem_file = "p.pddl";
  CHECK(setting_refused(s) ==
        "PpddlInputs::problem_file is only for a PPDDL domain (.pddl, .ppddl), not "
        "/nonexistent/never-read.rmdp");
  s = {};
  s.ppddl.discount = 0.5;
  CHECK_THAT(setting_refused(s), Catch::StartsWith("PpddlInputs::discount is only for a PPDDL"));
  s = {};
  s.ppddl.horizon = 3;
  CHECK_THAT(setting_refused(s), Catch::StartsWith("PpddlInputs::horizon is only for a PPDDL"));
  auto refused_for_ppddl = [](const domain::PpddlInputs& inputs) {
    try {
      domain::validate(inputs, "/nonexistent/x.PDDL");  // the extension in any case
    } catch (const SettingsError& e) {
      return e.setting() + " " + e.problem();
    }
    return std::string("accepted");
  };
  domain::PpddlInputs inputs;
  inputs.discount = 1.0;
  CHECK(refused_for_ppddl(inputs) == "PpddlInputs::discount must be in [0, 1), got 1");
  inputs.discount = 0.0;
  inputs.horizon = 0;
  CHECK(refused_for_ppddl(inputs) == "PpddlInputs::horizon must be at least 1, got 0");
  inputs.horizon = 1;
  inputs.problem_file = "p.pddl";
  CHECK(refused_for_ppddl(inputs) == "accepted");
  CHECK(domain::is_ppddl_file("a/b.ppddl"));
  CHECK(domain::is_ppddl_file("b.Pddl"));
  CHECK_FALSE(domain::is_ppddl_file("b.rmdp"));
  CHECK_FALSE(domain::is_ppddl_file("pddl"));
}

TEST_CASE(
    "load_task reads a PPDDL domain and its problem, confined as in-process, with the "
    "discount and horizon of its settings",
    "[load_task][ppddl]") {
  const auto domain_path = test::write_domain("load-task-ppddl", R"((define (domain hop)
  (:requirements :strips :typing :probabilistic-effects)
  (:types spot)
  (:predicates (at ?s - spot) (link ?a ?b - spot))
  (:action hop
    :parameters (?a ?b - spot)
    :precondition (and (at ?a) (link ?a ?b))
    :effect (probabilistic 0.5 (and (not (at ?a)) (at ?b)))))
)",
                                              "hop.pddl");
  const auto problem_path = test::write_domain("load-task-ppddl", R"((define (problem hop-3)
  (:domain hop)
  (:objects s1 s2 s3 - spot)
  (:init (at s1) (link s1 s2) (link s2 s3))
  (:goal (at s3)))
)",
                                               "hop-3.pddl");
  domain::TaskSettings settings;
  settings.ppddl.problem_file = problem_path.string();
  settings.ppddl.discount = 0.5;
  settings.ppddl.horizon = 7;
  const domain::CompiledFile confined = domain::load_task(domain_path.string(), settings);
  CHECK(confined.task.model.num_states() == 3);
  CHECK(confined.task.model.discount() == 0.5);
  CHECK(confined.task.model.horizon() == 7);
  const std::string unconfined = test::in_plain_child([&] {
    domain::TaskSettings s = settings;
    s.confined = false;
    return dump(domain::load_task(domain_path.string(), s));
  });
  CHECK(unconfined == dump(confined));
  // Without the problem file the domain file alone holds no problem: an error of the front end.
  settings.ppddl.problem_file.clear();
  CHECK_THROWS_AS(domain::load_task(domain_path.string(), settings), Error);
}

namespace {

// n independent switches, each switched on by its own action: 2^n states.
std::string switches(int n) {
  return "domain switches;\ntype sw;\nconstants { s1..s" + std::to_string(n) +
         " : sw; }\nfluent on(sw);\n"
         "action flip(S: sw) {\n  pre {| \\+ on(S) |};\n  outcome 1 { add on(S); }\n}\n"
         "goal {| \\+ (sw(S), \\+ on(S)) |};\ninitial { 1: ; }\n";
}

// True when this process has no child left, running or unreaped.
bool no_child_left() {
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD;
}

}  // namespace

TEST_CASE("load_task stops a confined compile when CompileOptions::stop asks, killing the child",
          "[load_task][stop]") {
  // 2^17 states: seconds of work, stopped after about 200 ms.
  const auto path = test::write_domain("load-task-stop", switches(17)).string();
  REQUIRE(no_child_left());
  domain::TaskSettings settings;
  std::size_t calls = 0;
  settings.compile.stop = [&] { return ++calls == 3; };
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    (void)domain::load_task(path, settings);
    FAIL("the compilation was not stopped");
  } catch (const confinement::Error& e) {
    FAIL("a stop is not a confinement failure: " << e.what());
  } catch (const domain::DomainError& e) {
    FAIL("a stop is not a domain error: " << e.what());
  } catch (const Stopped& e) {
    message = e.what();
  }
  CHECK(calls == 3);  // asked by this process while the child ran, not again once it said stop
  CHECK_THAT(message, Catch::StartsWith(path + ": compilation stopped: confined work stopped on "
                                               "request after "));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));
  CHECK(no_child_left());
  CHECK_FALSE(kb::Engine::prolog_initialised());

  // In this process the search asks it between its batches.
  const std::string out = test::in_plain_child([&] {
    domain::TaskSettings s = in_process();
    std::size_t asked = 0;
    s.compile.stop = [&] { return ++asked == 4; };
    try {
      domain::load_task(path, s);
    } catch (const Stopped& e) {
      return "Stopped after " + std::to_string(asked) + " calls: " + e.what();
    }
    return std::string("not stopped");
  });
  CHECK_THAT(out, Catch::StartsWith("Stopped after 4 calls: " + path +
                                    ": compilation stopped on request after ") &&
                      Catch::Contains(" states expanded, "));
}

TEST_CASE("a stop that never asks to stop changes nothing of what load_task gives",
          "[load_task][stop]") {
  const auto path = test::write_domain("load-task-no-stop", switches(8)).string();
  domain::TaskSettings settings;
  const std::string plain = dump(domain::load_task(path, settings));
  std::size_t calls = 0;
  settings.compile.stop = [&] {
    ++calls;
    return false;
  };
  CHECK(dump(domain::load_task(path, settings)) == plain);
  CHECK(calls >= 1);
  const std::string unconfined = test::in_plain_child([&] {
    domain::TaskSettings s = settings;
    s.confined = false;
    std::size_t asked = 0;
    s.compile.stop = [&] {
      ++asked;
      return false;
    };
    const std::string text = dump(domain::load_task(path, s));
    return (asked >= 1 ? "" : "never asked ") + text;
  });
  CHECK(unconfined == plain);
}
