// The compilation's search on several threads gives what the sequential search gives: the same
// states, actions, transitions and numbering, and the same first error in queue order.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "task_dump.hpp"

using namespace rmdp;
using Catch::Matchers::Contains;

namespace {

// A W x W grid: four moves with a slip, one derived predicate, a goal in the far corner, b0 a
// row; `extra` is added to the text (a constraint, a knowledge base).
std::string grid(int width, const std::string& extra = "") {
  std::ostringstream d;
  d << "domain grid;\ntype coord;\nconstants { 1.." << width << " : coord; }\n"
    << "fluent x(coord), y(coord);\nderived diagonal;\nstatic succ(coord, coord);\nfacts {";
  for (int i = 1; i < width; ++i) d << " succ(" << i << ", " << i + 1 << ");";
  d << " }\nkb {|\ndiagonal :- x(I), y(I).\n|}\n"
    << "action east { pre {| x(I), succ(I, J) |} outcome 0.9 { add x(J); del x(I); } outcome 0.1 "
       "{ } }\n"
    << "action west { pre {| x(I), succ(J, I) |} outcome 0.9 { add x(J); del x(I); } outcome 0.1 "
       "{ } }\n"
    << "action north { pre {| y(I), succ(I, J) |} outcome 0.8 { add y(J); del y(I); } outcome 0.2 "
       "{ } }\n"
    << "action south { pre {| y(I), succ(J, I) |} outcome 0.7 { add y(J); del y(I); } outcome 0.3 "
       "{ } }\n"
    << "reward 1 when {| x(" << width << "), y(" << width << ") |};\n"
    << "reward -0.5 when {| diagonal |};\n"
    << "goal {| x(" << width << "), y(" << width << ") |};\n"
    << "initial uniform { x(1), y(J) } where {| coord(J) |};\n"
    << extra << "discount 0.95;\nhorizon 500;\n";
  return d.str();
}

domain::CompileOptions on(std::size_t threads) {
  domain::CompileOptions options;
  options.threads = threads;
  return options;
}

std::string dump_with(const domain::Domain& d, std::size_t threads) {
  return test::dump(domain::compile(d, {}, on(threads)));
}

std::string error_with(const domain::Domain& d, std::size_t threads,
                       domain::CompileOptions options = {}) {
  options.threads = threads;
  try {
    domain::compile(d, {}, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("a generated grid compiles to the same task on 1, 2 and 3 threads", "[parallel]") {
  const domain::Domain d = domain::check(dsl::parse_text(grid(40), "grid.rmdp"));
  const std::string one = dump_with(d, 1);
  CHECK_THAT(one, Contains("1600 4 "));  // 40 x 40 states, four actions
  CHECK(dump_with(d, 2) == one);
  CHECK(dump_with(d, 3) == one);
  // More threads than states in the first levels of the search, and the default (every core).
  CHECK(dump_with(d, 8) == one);
  CHECK(dump_with(d, 0) == one);
}

TEST_CASE("the shipped domains compile to the same task on 1, 2 and 3 threads", "[parallel]") {
  const std::string root = std::string(RMDP_SOURCE_DIR) + "/domains/";
  struct Case {
    std::string file, problem;
  };
  const std::vector<Case> cases = {
      {"blocksworld.rmdp", ""},
      {"keys_doors.rmdp", ""},
      {"navigation.rmdp", ""},
      {"ppddl/triangle_tire/domain.pddl", "ppddl/triangle_tire/p02.pddl"},
      {"ppddl/elevators/domain.pddl", "ppddl/elevators/p01.pddl"},
      {"ppddl/exploding_blocks/p02.pddl", ""},
  };
  for (const Case& c : cases) {
    INFO(c.file << " " << c.problem);
    domain::PpddlInputs inputs;
    if (!c.problem.empty()) inputs.problem_file = root + c.problem;
    const domain::Domain d = domain::load_domain(root + c.file, inputs);
    const std::string one = dump_with(d, 1);
    CHECK(dump_with(d, 2) == one);
    CHECK(dump_with(d, 3) == one);
  }
}

TEST_CASE("a violated constraint is the first in queue order on any number of threads",
          "[parallel]") {
  // Every state with x(I), I >= 12 breaks it: the breadth-first search meets x(12) ∧ y(1)...
  // first among them (b0 is the column x(1), and y's slip keeps the row order).
  const domain::Domain d =
      domain::check(dsl::parse_text(grid(20, "constraint far {| x(I), I >= 12 |}\n"), "grid.rmdp"));
  const std::string one = error_with(d, 1);
  CHECK_THAT(one, Contains("integrity constraint 'far' is violated in the reachable state x(12)"));
  CHECK(error_with(d, 2) == one);
  CHECK(error_with(d, 3) == one);
}

TEST_CASE("a time limit is reported for the first state in queue order on any number of threads",
          "[parallel]") {
  // The states with x(4) loop forever: each runs into the time limit.
  const domain::Domain d = domain::check(dsl::parse_text(
      grid(6, "derived slow;\nkb {|\nslow :- x(4), repeat, fail.\n|}\n"), "grid.rmdp"));
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(50);
  const std::string one = error_with(d, 1, options);
  CHECK_THAT(one, Contains("time limit"));
  CHECK_THAT(one, Contains("x(4)"));
  CHECK(error_with(d, 2, options) == one);
  CHECK(error_with(d, 3, options) == one);
}

TEST_CASE("CompileOptions::threads is at most the engine's most threads", "[parallel]") {
  const domain::Domain d = domain::check(dsl::parse_text(grid(3), "grid.rmdp"));
  CHECK(error_with(d, 1025) == "CompileOptions::threads must be at most 1024, got 1025");
}
