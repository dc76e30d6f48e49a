// Runs grouped per task and over a domain's tasks, per part and grid point.

#include <catch2/catch.hpp>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/figures.hpp"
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

TEST_CASE("two domain files declaring one domain name are told apart by their file", "[report]") {
  const fs::path dir = scratch_folder("report-groups-two-files");
  StudyFolder s = report_study();
  s.tasks.push_back({"grid", {{"goal", "81"}}, "copy/grid.rmdp"});
  s.runs.push_back(make_run("d0", "sarsa", "sarsa", 2, 0, {1, 1, 1, 1}));
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  CHECK(rmdp::experiment::task_domains(study) ==
        std::vector<std::string>{"grid (grid.rmdp)", "grid (grid.rmdp)", "grid (copy/grid.rmdp)"});
  const auto groups = rmdp::experiment::group_runs(study);
  // The copy's one task is a domain of its own: its group is not pooled with grid.rmdp's tasks.
  REQUIRE(groups.size() == 11);
  CHECK(groups.back().domain == "grid (copy/grid.rmdp)");
  CHECK(groups.back().task == std::optional<std::size_t>(2));
  // Every figure has a file name of its own.
  std::vector<std::string> names;
  for (const auto& f :
       rmdp::experiment::figure_scripts(rmdp::experiment::all_curves(groups, {1}), {}, 1))
    names.push_back(f.name);
  std::vector<std::string> unique = names;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  CHECK(unique.size() == names.size());
  CHECK(std::find(names.begin(), names.end(), "learning_grid__copy_grid_rmdp__task2") !=
        names.end());
  fs::remove_all(dir);
}
