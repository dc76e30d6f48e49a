// Transfer matrices: past policies counted by the task they were learned on.

#include <catch2/catch.hpp>

#include <sstream>
#include <vector>

#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("the transfer matrix counts past policies by their source task", "[report]") {
  const Loaded l = load("report-transfer");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto matrices = rmdp::experiment::transfer_matrices(l.study, groups);
  REQUIRE(matrices.size() == 1);
  const auto& m = matrices[0];
  CHECK(m.part->name == "reuse");
  CHECK(m.targets == std::vector<std::size_t>{0, 1});
  REQUIRE(m.sources.size() == 2);
  CHECK(m.sources[0].label == "goal=4");
  CHECK(m.sources[1].label == "goal=12");
  CHECK(m.share == std::vector<std::vector<double>>{{0.0, 0.5}, {0.25, 0.0}});
  // Leave-one-out: a target's own task is no source at all, not a share of 0.
  CHECK(m.has_source == std::vector<std::vector<bool>>{{false, true}, {true, false}});
  std::ostringstream csv;
  rmdp::experiment::write_transfer_csv(csv, l.study, matrices);
  CHECK(csv.str() ==
        "part,param.epsilon,target,source,source_results,source_label,episodes,share\n"
        "reuse,,0,0,,goal=4,4,\n"
        "reuse,,0,1,,goal=12,4,0.5\n"
        "reuse,,1,0,,goal=4,4,0.25\n"
        "reuse,,1,1,,goal=12,4,\n");
  fs::remove_all(l.dir);
}

TEST_CASE("a source that was offered but never chosen is a measured 0", "[report]") {
  const fs::path dir = scratch_folder("report-transfer-unchosen");
  StudyFolder s = report_study();
  for (FolderRun& r : s.runs)
    if (r.id == "c1") r.episodes[3].policy = PolicyKind::concrete;
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  const auto matrices =
      rmdp::experiment::transfer_matrices(study, rmdp::experiment::group_runs(study));
  REQUIRE(matrices.size() == 1);
  CHECK(matrices[0].share[1] == std::vector<double>{0.0, 0.0});
  CHECK(matrices[0].has_source[1] == std::vector<bool>{true, false});
  fs::remove_all(dir);
}

TEST_CASE("sources of another study replace this study's columns, in task order", "[report]") {
  const fs::path dir = scratch_folder("report-transfer-other");
  StudyFolder s = report_study();
  for (FolderRun& r : s.runs) {
    if (r.id == "c0")
      r.sources = {SourceRun{"x1", 1, 0, "other", "other"},
                   SourceRun{"x0", 0, 0, "other", "other"}};
    if (r.id == "c1") r.sources = {SourceRun{"x0", 0, 0, "other", "other"}};
  }
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  const auto matrices =
      rmdp::experiment::transfer_matrices(study, rmdp::experiment::group_runs(study));
  REQUIRE(matrices.size() == 1);
  const auto& m = matrices[0];
  // No target had one of this study's tasks as a source: those columns go. The other study's
  // tasks come in task order, though task 1 was met first.
  REQUIRE(m.sources.size() == 2);
  CHECK(m.sources[0].results == "other");
  CHECK(m.sources[0].task == 0);
  CHECK(m.sources[1].task == 1);
  CHECK(m.sources[0].label == "other task 0");
  // c0 followed past1 (its sources[0], other task 1) in 2 of 4 episodes; c1 past1 = other task 0.
  CHECK(m.share == std::vector<std::vector<double>>{{0.0, 0.5}, {0.25, 0.0}});
  CHECK(m.has_source == std::vector<std::vector<bool>>{{true, true}, {true, false}});
  fs::remove_all(dir);
}
