// The runs a transfer reuses: with `vary`, the tasks of the target's domain file equal to it on
// every other task parameter; from a swept source part, the grid point with the target's values
// of the swept keys; within a file and from another experiment file; run and reported.

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/report.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "rmdp/5_applications/experiment/study.hpp"
#include "rmdp/5_applications/experiment/study_runner.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"
#include "study_fixture.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using namespace rmdp::experiment;
using rmdp::test::StudyFixture;
namespace fs = std::filesystem;

namespace {

std::vector<std::size_t> source_tasks(const RunSpec& run) {
  std::vector<std::size_t> tasks;
  for (const SourceRun& source : run.sources) tasks.push_back(source.task);
  return tasks;
}

/// Run ids of a study by part, swept values, task and run number.
using IdKey = std::tuple<std::string, Assignments, std::size_t, std::size_t>;
std::map<IdKey, std::string> ids_by_key(const Study& study) {
  std::map<IdKey, std::string> ids;
  for (const RunSpec& run : study.runs) ids[{run.part, run.swept, run.task, run.run}] = run.id;
  return ids;
}

std::string value_of(const Assignments& assignments, const std::string& key) {
  for (const auto& [name, value] : assignments)
    if (name == key) return value;
  return "(none)";
}

// Goal x slip on a.rmdp (tasks 0..5: goal 4, 12, 81 varying slowest, slip p0, p10), and goal
// on b.rmdp at slip p0 (tasks 6, 7).
const std::string goal_by_slip = R"(
[experiment]
name = "vary"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [4, 12, 81], slip = ["p0", "p10"] }
[[domain]]
file = "b.rmdp"
tasks = { goal = [4, 12], slip = "p0" }
[[algorithm]]
name = "s2l"
algorithm = "s2l"
[[algorithm]]
name = "reuse"
algorithm = "s2l"
transfer = { from = "s2l", vary = ["goal"] }
[[algorithm]]
name = "all"
algorithm = "s2l"
transfer = { from = "s2l", vary = ["goal"], tasks = "all" }
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = 0;
  while ((at = text.find(from, at)) != std::string::npos) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

}  // namespace

TEST_CASE("vary: a task's sources are the tasks of its domain file with its other parameters",
          "[experiment][experiment_file][transfer]") {
  StudyFixture f;
  const Study study = f.read(goal_by_slip);
  REQUIRE(study.tasks.size() == 8);
  CHECK(study.tasks[1].parameters == Assignments{{"goal", "4"}, {"slip", "p10"}});
  CHECK(study.num_stages() == 2);
  // The other goals of the same slip and file; with tasks = "all" the task itself too.
  const std::map<std::size_t, std::vector<std::size_t>> others = {
      {0, {2, 4}}, {1, {3, 5}}, {2, {0, 4}}, {3, {1, 5}},
      {4, {0, 2}}, {5, {1, 3}}, {6, {7}},    {7, {6}}};
  const std::map<IdKey, std::string> ids = ids_by_key(study);
  std::size_t targets = 0;
  for (const RunSpec& run : study.runs) {
    if (run.part == "s2l") continue;
    ++targets;
    INFO(run.part << " on task " << run.task << ", run " << run.run);
    CHECK(run.stage == 1);
    REQUIRE(run.transfer.has_value());
    CHECK(run.transfer->vary == std::vector<std::string>{"goal"});
    std::vector<std::size_t> expected = others.at(run.task);
    if (run.part == "all") {
      expected.push_back(run.task);
      std::sort(expected.begin(), expected.end());
    }
    CHECK(source_tasks(run) == expected);
    for (const SourceRun& source : run.sources) {
      CHECK(source.run == run.run);
      CHECK(source.id == ids.at({"s2l", {}, source.task, source.run}));
      CHECK(value_of(study.tasks[source.task].parameters, "slip") ==
            value_of(study.tasks[run.task].parameters, "slip"));
    }
  }
  CHECK(targets == 2 * 8 * 2);
  CHECK(study.resolved_json.find(R"("vary":["goal"])") != std::string::npos);
}

TEST_CASE("vary: without it, or varying every parameter, the sources and ids are today's",
          "[experiment][experiment_file][transfer]") {
  StudyFixture f;
  const Study plain = f.read(replaced(goal_by_slip, ", vary = [\"goal\"]", ""));
  const Study every =
      f.read(replaced(goal_by_slip, "vary = [\"goal\"]", "vary = [\"slip\", \"goal\"]"));
  const Study by_goal = f.read(goal_by_slip);
  // Without vary, every task of the file is a source, as before vary existed.
  CHECK(plain.resolved_json.find(R"("vary":)") == std::string::npos);
  for (const RunSpec& run : plain.runs) {
    if (run.part != "reuse") continue;
    std::vector<std::size_t> expected;
    for (std::size_t t = run.task < 6 ? 0 : 6; t < (run.task < 6 ? 6u : 8u); ++t)
      if (t != run.task) expected.push_back(t);
    CHECK(source_tasks(run) == expected);
  }
  // Varying every parameter the tasks have leaves every task of the file a source: the runs'
  // results, and so their ids, are those without vary.
  REQUIRE(every.runs.size() == plain.runs.size());
  REQUIRE(by_goal.runs.size() == plain.runs.size());
  for (std::size_t i = 0; i < plain.runs.size(); ++i) {
    CHECK(every.runs[i].id == plain.runs[i].id);
    CHECK(source_tasks(every.runs[i]) == source_tasks(plain.runs[i]));
    // Other sources are other settings of a target (the tasks of b.rmdp, all at slip p0, keep
    // theirs); the source runs stay.
    const bool same_sources = source_tasks(by_goal.runs[i]) == source_tasks(plain.runs[i]);
    CHECK(same_sources == (plain.runs[i].part == "s2l" || plain.runs[i].task >= 6));
    CHECK((by_goal.runs[i].id == plain.runs[i].id) == same_sources);
  }
}

TEST_CASE("vary: a parameter one task has and another lacks is one in which they differ",
          "[experiment][experiment_file][transfer]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "absent"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = [{ goal = [4, 12], slip = "p0" }, { goal = [4, 12] }]
[[algorithm]]
name = "s2l"
algorithm = "s2l"
[[algorithm]]
name = "reuse"
algorithm = "s2l"
transfer = { from = "s2l", vary = ["goal"] }
)");
  const std::map<std::size_t, std::vector<std::size_t>> expected = {
      {0, {1}}, {1, {0}}, {2, {3}}, {3, {2}}};
  for (const RunSpec& run : study.runs)
    if (run.part == "reuse") CHECK(source_tasks(run) == expected.at(run.task));
}

TEST_CASE("a swept source: each target grid point takes the grid point of its own values",
          "[experiment][experiment_file][transfer]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "swept"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [4, 12, 81] }
[defaults]
epsilon = [0.1, 0.2]
[[algorithm]]
name = "s2l"
algorithm = "s2l"
trace_decay = [0.8, 0.9]
[[algorithm]]
name = "reuse"
algorithm = "s2l"
trace_decay = 0.9
transfer = { from = "s2l" }
[[algorithm]]
name = "fixed"
algorithm = "s2l"
epsilon = 0.2
trace_decay = 0.8
transfer = { from = "s2l" }
)");
  CHECK(study.num_stages() == 2);
  REQUIRE(study.runs.size() == (4 + 2 + 1) * 3 * 2);
  const std::map<IdKey, std::string> ids = ids_by_key(study);
  std::set<std::string> epsilons;
  for (const RunSpec& run : study.runs) {
    if (run.part == "s2l") continue;
    INFO(run.part << " at " << value_of(run.swept, "epsilon") << " on task " << run.task);
    const std::string epsilon = run.part == "fixed" ? "0.2" : value_of(run.swept, "epsilon");
    epsilons.insert(run.part + " " + epsilon);
    const Assignments point = {{"epsilon", epsilon},
                               {"trace_decay", run.part == "reuse" ? "0.9" : "0.8"}};
    REQUIRE(run.sources.size() == 2);
    for (const SourceRun& source : run.sources)
      CHECK(source.id == ids.at({"s2l", point, source.task, source.run}));
  }
  CHECK(epsilons == std::set<std::string>{"fixed 0.2", "reuse 0.1", "reuse 0.2"});
}

TEST_CASE("from another experiment file: vary and a swept source part as within a file",
          "[experiment][experiment_file][transfer]") {
  StudyFixture f;
  f.folder.write("sources/source.toml", R"(
[experiment]
name = "sources"
runs = 1
[[domain]]
file = "../a.rmdp"
tasks = { goal = [4, 12, 81], slip = ["p0", "p10"] }
[[algorithm]]
name = "learned"
algorithm = "s2l"
epsilon = [0.1, 0.2]
save = ["abstract_policy"]
)");
  const Study source = read_experiment_file(f.folder.path() / "sources/source.toml");
  const Study study = f.read(R"(
[experiment]
name = "target"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { goal = [12, 95], slip = "p10" }
[[algorithm]]
name = "reuse"
algorithm = "s2l"
epsilon = [0.2, 0.1]
transfer = { from = "learned", experiment = "sources/source.toml", results = "out", vary = ["goal"] }
)");
  const std::map<IdKey, std::string> ids = ids_by_key(source);
  REQUIRE(study.runs.size() == 4);
  for (const RunSpec& run : study.runs) {
    // The source's tasks at slip p10 (1, 3, 5: goals 4, 12, 81) but the one of goal 12.
    const std::vector<std::size_t> expected =
        run.task == 0 ? std::vector<std::size_t>{1, 5} : std::vector<std::size_t>{1, 3, 5};
    CHECK(source_tasks(run) == expected);
    for (const SourceRun& s : run.sources) {
      CHECK(s.results == (f.folder.path() / "out").lexically_normal());
      CHECK(s.id == ids.at({"learned", run.swept, s.task, s.run}));
    }
  }
}

TEST_CASE(
    "goal x slip with vary = [\"goal\"] and a swept source runs, and its report matrices "
    "have the same-slip sources only",
    "[experiment][study][transfer][report]") {
  StudyFixture f;
  const fs::path domain = fs::path(RMDP_SOURCE_DIR) / "domains/navigation.rmdp";
  const Study study = f.read(R"(
[experiment]
name = "navigation-vary"
runs = 1
episodes = 3
[[domain]]
file = ")" + domain.string() +
                             R"("
tasks = { goal = [4, 12], slip = ["p0", "p10"] }
[defaults]
epsilon = [0.1, 0.2]
[[algorithm]]
name = "s2l"
algorithm = "s2l"
[[algorithm]]
name = "reuse"
algorithm = "s2l"
transfer = { from = "s2l", vary = ["goal"] }
)");
  StudyRunSettings settings;
  settings.out = f.folder.path() / "results";
  settings.jobs = 2;
  const std::atomic<bool> stop{false};
  REQUIRE(run_study(study, settings, stop).finished_now == 16);

  const StoredStudy stored = load_stored_study(settings.out);
  REQUIRE(stored.runs.size() == 16);
  REQUIRE(stored.parts.size() == 2);
  REQUIRE(stored.parts[1].transfer.has_value());
  CHECK(stored.parts[1].transfer->vary == std::vector<std::string>{"goal"});
  std::map<std::string, const StoredRun*> by_id;
  for (const StoredRun& run : stored.runs) by_id[run.id] = &run;
  // Tasks: goal 4 at p0, p10 (0, 1), goal 12 at p0, p10 (2, 3): each reuses the other goal.
  const std::map<std::size_t, std::size_t> other_goal = {{0, 2}, {1, 3}, {2, 0}, {3, 1}};
  for (const StoredRun& run : stored.runs) {
    if (run.part != "reuse") continue;
    REQUIRE(run.sources.size() == 1);
    CHECK(run.sources[0].task == other_goal.at(run.task));
    const StoredRun& source = *by_id.at(run.sources[0].id);
    CHECK(source.part == "s2l");
    CHECK(source.swept == run.swept);
  }
  const std::vector<TransferMatrix> matrices = transfer_matrices(stored, group_runs(stored));
  REQUIRE(matrices.size() == 2);  // one per grid point of reuse
  for (const TransferMatrix& m : matrices) {
    CHECK(m.targets == std::vector<std::size_t>{0, 1, 2, 3});
    REQUIRE(m.sources.size() == 4);
    for (std::size_t t = 0; t < 4; ++t)
      for (std::size_t s = 0; s < 4; ++s)
        CHECK(m.has_source[t][s] == (m.sources[s].task == other_goal.at(m.targets[t])));
  }
  // The report's summary: a share only where a target had a source, one matrix per grid point.
  ReportSettings report;
  report.out = f.folder.path() / "report";
  report.figures = false;
  write_report(stored, report);
  const nlohmann::json summary =
      nlohmann::json::parse(rmdp::test::read_text(report.out / "summary.json"));
  REQUIRE(summary["transfer"].size() == 2);
  for (const nlohmann::json& m : summary["transfer"]) {
    REQUIRE(m["share"].size() == 4);
    for (std::size_t t = 0; t < 4; ++t)
      for (std::size_t s = 0; s < 4; ++s)
        CHECK(m["share"][t][s].is_null() != (s == other_goal.at(t)));
  }
}
