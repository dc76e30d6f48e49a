// Runs grouped per task and over a domain's tasks, per part and grid point.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/report_groups.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("groups are per task, then all tasks of the domain, per part and grid point",
          "[report]") {
  const Loaded l = load("report-groups");
  const std::vector<rmdp::experiment::RunGroup> groups = rmdp::experiment::group_runs(l.study);
  std::vector<std::string> names;
  for (const auto& g : groups)
    names.push_back((g.task ? std::to_string(*g.task) : std::string("all")) + " " + g.part->name +
                    " " + rmdp::experiment::assignments_label(g.swept) + " " +
                    std::to_string(g.runs.size()));
  CHECK(names == std::vector<std::string>{"0 sarsa  2", "0 eps epsilon=0.1 1",
                                          "0 eps epsilon=0.2 1", "0 reuse  1", "1 sarsa  1",
                                          "1 reuse  1", "all sarsa  3", "all eps epsilon=0.1 1",
                                          "all eps epsilon=0.2 1", "all reuse  2"});
  fs::remove_all(l.dir);
}
