// runs.csv: the tidy table of every episode, and CSV fields.

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/tidy_csv.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("runs.csv has the study's columns and one row per episode", "[report]") {
  const Loaded l = load("report-runs");
  std::ostringstream out;
  rmdp::experiment::write_runs_csv(out, l.study);
  const std::vector<std::string> lines = lines_of(out.str());
  REQUIRE(lines.size() == 1 + 7 * 4);  // 7 finished runs of 4 episodes
  CHECK(lines[0] ==
        "domain,task.goal,part,algorithm,param.epsilon,run,seed,episode,policy,past,steps,return,"
        "discounted_return,goal,truncated,groundings,grounding_fallbacks,absent_fallbacks,"
        "concrete_value,abstract_value");
  CHECK(lines[1] == "grid,4,sarsa,sarsa,,0,100,0,concrete,,10,2,1,1,0,0,0,0,,");
  CHECK(lines[9] == "grid,12,sarsa,sarsa,,0,100,0,concrete,,10,0,0,0,0,0,0,0,,");
  CHECK(lines[13] == "grid,4,eps,sarsa,0.1,0,100,0,concrete,,10,2,1,1,0,0,0,0,,");
  CHECK(lines[21] == "grid,4,reuse,s2l,,0,100,0,past1,1,10,2,1,1,0,0,0,0,,");
  CHECK(lines[28] == "grid,12,reuse,s2l,,0,100,3,past1,1,13,2,1,1,0,0,0,0,1.5,");
  fs::remove_all(l.dir);
}

TEST_CASE("csv fields with commas or quotes are quoted", "[report]") {
  CHECK(rmdp::experiment::csv_field("plain") == "plain");
  CHECK(rmdp::experiment::csv_field("[\"a\",\"b\"]") == "\"[\"\"a\"\",\"\"b\"\"]\"");
  CHECK(rmdp::experiment::csv_number(0.1) == "0.1");
  CHECK(rmdp::experiment::csv_number(std::nan("")).empty());
}
