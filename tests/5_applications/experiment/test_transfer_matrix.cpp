// Transfer matrices: past policies counted by the task they were learned on.

#include <catch2/catch.hpp>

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
