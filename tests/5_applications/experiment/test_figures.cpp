// The figure scripts: their names, two of them against golden files.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/figures.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("the figure scripts equal the golden ones", "[report]") {
  const Loaded l = load("report-scripts");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto curves = rmdp::experiment::all_curves(groups, {1, 3});
  const auto matrices = rmdp::experiment::transfer_matrices(l.study, groups);
  const auto scripts = rmdp::experiment::figure_scripts(curves, matrices, 3);
  std::vector<std::string> names;
  for (const auto& s : scripts) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"learning_grid_task0", "learning_grid_task1",
                                          "values_grid_task1", "learning_grid_all",
                                          "values_grid_all", "usage_reuse_grid_all",
                                          "transfer_reuse"});
  const fs::path golden = fs::path(RMDP_SOURCE_DIR) / "tests/5_applications/experiment/data";
  for (const auto& s : scripts) {
    if (s.name != "learning_grid_task0" && s.name != "transfer_reuse") continue;
    const fs::path expect = golden / (s.name + ".gp");
    if (!fs::exists(expect) && std::getenv("RMDP_WRITE_EXPECT"))
      StudyFolder::write_text(expect, s.script);
    INFO(s.name);
    CHECK(s.script == read(expect));
  }
  fs::remove_all(l.dir);
}

TEST_CASE("every figure's key is outside the data, and each draws SVG, PNG and PDF", "[report]") {
  const Loaded l = load("report-keys");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto curves = rmdp::experiment::all_curves(groups, {1, 3});
  const auto matrices = rmdp::experiment::transfer_matrices(l.study, groups);
  for (const auto& s : rmdp::experiment::figure_scripts(curves, matrices, 3)) {
    INFO(s.name);
    std::size_t keys = 0;
    std::istringstream lines(s.script);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("set key", 0) == 0) {
        ++keys;
        CHECK(line.find(" outside ") != std::string::npos);
      }
    CHECK(keys == 1);
    CHECK(s.script.find("set terminal pdfcairo size 7in,") != std::string::npos);
    CHECK(s.script.find("set terminal pngcairo size 1600,") != std::string::npos);
  }
  fs::remove_all(l.dir);
}

TEST_CASE("a key of long titles goes below the plot, which keeps its width", "[report]") {
  const fs::path dir = scratch_folder("report-long-key");
  StudyFolder s = report_study();
  for (FolderRun& r : s.runs)
    if (r.id == "b0") r.swept = {{"epsilon", "[\"a_long_type_name\",\"another_one\"]"}};
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  const auto groups = rmdp::experiment::group_runs(study);
  const auto scripts =
      rmdp::experiment::figure_scripts(rmdp::experiment::all_curves(groups, {1}), {}, 1);
  REQUIRE(!scripts.empty());
  const std::string& task0 = scripts.front().script;
  REQUIRE(scripts.front().name == "learning_grid_task0");
  CHECK(task0.find("set key outside center bottom horizontal box opaque maxcols 1\n") !=
        std::string::npos);
  CHECK(task0.find("set key outside right") == std::string::npos);
  // Four lines (sarsa, eps at both points, reuse) below the plot: four rows more.
  CHECK(task0.find("size 800,552 ") != std::string::npos);
  CHECK(task0.find("set bmargin 9\n") != std::string::npos);
  fs::remove_all(dir);
}
