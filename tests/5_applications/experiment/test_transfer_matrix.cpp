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
  fs::remove_all(l.dir);
}
