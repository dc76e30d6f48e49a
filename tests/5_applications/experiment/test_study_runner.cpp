// Running a study: every run persists on its own, finished runs are skipped, and neither threads,
// shards, resumes nor stops change a byte of the results.

#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/run_store.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "rmdp/5_applications/experiment/study_runner.hpp"
#include "support/hand_study.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace rmdp;
using namespace rmdp::experiment;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rmdp-study-runner-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

StudyRunOutcome run(const Study& study, const fs::path& out, std::size_t jobs = 1,
                    std::size_t shard = 1, std::size_t shards = 1) {
  StudyRunSettings settings;
  settings.out = out;
  settings.jobs = jobs;
  settings.shard = shard;
  settings.shards = shards;
  settings.command = "test";
  const std::atomic<bool> stop{false};
  return run_study(study, settings, stop);
}

const fs::path reference_folder = fresh_folder("reference");

/// The uninterrupted single-process run every other way of running must equal.
const std::map<std::string, std::string>& reference() {
  static const std::map<std::string, std::string> files = [] {
    const fs::path& out = reference_folder;
    const StudyRunOutcome outcome = run(test::hand_study(), out);
    REQUIRE(outcome.finished_now == test::hand_study().runs.size());
    return test::folder_files(out);
  }();
  return files;
}

std::size_t temporaries(const fs::path& out) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    n += e.path().filename().string().starts_with(".tmp-");
  return n;
}

}  // namespace

TEST_CASE("shard_runs: shards are disjoint, cover the study, and agree with stages", "[study]") {
  const Study study = test::hand_study(3);
  std::multiset<std::size_t> all;
  for (std::size_t k = 1; k <= 3; ++k) {
    const std::vector<std::size_t> mine = shard_runs(study, k, 3);
    CHECK(mine == shard_runs(study, k, 3));
    CHECK_FALSE(mine.empty());
    std::vector<std::size_t> by_stage = shard_runs(study, k, 3, 0);
    const std::vector<std::size_t> stage1 = shard_runs(study, k, 3, 1);
    by_stage.insert(by_stage.end(), stage1.begin(), stage1.end());
    CHECK(by_stage == mine);
    for (std::size_t i : stage1) CHECK(study.runs[i].stage == 1);
    all.insert(mine.begin(), mine.end());
  }
  CHECK(all.size() == study.runs.size());
  CHECK(std::set<std::size_t>(all.begin(), all.end()).size() == study.runs.size());
  CHECK(shard_runs(study, 1, 1).size() == study.runs.size());
  const SettingsError e = test::expect_throw<SettingsError>([&] { shard_runs(study, 4, 3); });
  CHECK(e.setting() == "StudyRunSettings::shard");
  CHECK_THROWS_AS(shard_runs(study, 0, 3), SettingsError);
  CHECK_THROWS_AS(shard_runs(study, 1, 0), SettingsError);
}

TEST_CASE("run_study: every run has its folder and records", "[study]") {
  const Study study = test::hand_study();
  const auto& files = reference();
  CHECK(files.count("study.json") == 1);
  for (const RunSpec& spec : study.runs) {
    const std::string dir = "runs/" + spec.id + "/";
    REQUIRE(files.count(dir + "run.json") == 1);
    REQUIRE(files.count(dir + "episodes.csv") == 1);
    CHECK(files.count(dir + "q.csv") == (spec.save_q ? 1 : 0));
    CHECK(files.count(dir + "abstract_policy.json") == (spec.save_abstract_policy ? 1 : 0));
    const auto j = nlohmann::json::parse(files.at(dir + "run.json"));
    CHECK(j["format"] == "rmdp-run");
    CHECK(j["format_version"] == 2);
    CHECK(j["id"] == spec.id);
    CHECK(j["part"] == spec.part);
    CHECK(j["seed"] == std::to_string(spec.seed()));
    CHECK(j["task"]["domain"] == "keys_doors");
    CHECK(j["settings"]["max_steps"] == 60);
    CHECK(j["settings"]["discount"] == 0.95);  // the task's
    CHECK(j["sources"].size() == spec.sources.size());
    CHECK(j["results"]["optimal_value"].is_null() == (spec.settings.eval_every == 0));
    CHECK(j["results"]["policy_values"].size() ==
          (spec.part == "sarsa" ? 0u : 2u + spec.sources.size()));
    std::vector<std::string> listed = j["files"];
    CHECK(std::find(listed.begin(), listed.end(), "episodes.csv") != listed.end());
    CHECK(std::find(listed.begin(), listed.end(), "provenance.json") != listed.end());
    // One row per episode, of this run and seed.
    const std::string& csv = files.at(dir + "episodes.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 12);
    CHECK(csv.find("\n" + std::to_string(spec.run) + "," + std::to_string(spec.seed()) + ",0,") !=
          std::string::npos);
  }
}

TEST_CASE("run_study: the folder reads back as the study it ran", "[study]") {
  const Study study = test::hand_study();
  reference();
  const StoredStudy stored = load_stored_study(reference_folder);
  CHECK(stored.name == "hand");
  CHECK(stored.missing.empty());
  CHECK(stored.ignored_folders == 0);
  REQUIRE(stored.runs.size() == study.runs.size());
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    CHECK(stored.runs[i].id == study.runs[i].id);
    CHECK(stored.runs[i].seed == study.runs[i].seed());
    CHECK(stored.runs[i].episodes.size() == 12);
    CHECK(stored.runs[i].sources.size() == study.runs[i].sources.size());
    CHECK(stored.runs[i].has_abstract_policy == study.runs[i].save_abstract_policy);
  }
}

TEST_CASE("run_study: finished runs are skipped, a missing one is redone identically", "[study]") {
  const Study study = test::hand_study();
  const fs::path out = fresh_folder("skip");
  run(study, out);
  const fs::file_time_type before =
      fs::last_write_time(out / "runs" / study.runs[0].id / "run.json");
  const StudyRunOutcome again = run(study, out);
  CHECK(again.finished_now == 0);
  CHECK(again.already_finished == study.runs.size());
  CHECK(fs::last_write_time(out / "runs" / study.runs[0].id / "run.json") == before);

  // A source run (of "s2l") and a plain run removed: only these two run again.
  fs::remove_all(out / "runs" / study.runs[0].id);
  fs::remove_all(out / "runs" / study.runs[4].id);
  const StudyRunOutcome resumed = run(study, out);
  CHECK(resumed.finished_now == 2);
  CHECK(resumed.already_finished == study.runs.size() - 2);
  CHECK(test::folder_files(out) == reference());
}

TEST_CASE("run_study: a run folder a power loss emptied is run again", "[study]") {
  const Study study = test::hand_study();
  const fs::path out = fresh_folder("damaged");
  run(study, out);
  // The folder was renamed into place, but its CSV never reached the disk.
  std::ofstream(out / "runs" / study.runs[3].id / "episodes.csv", std::ios::trunc).flush();
  const StudyRunOutcome resumed = run(study, out);
  CHECK(resumed.damaged == 1);
  CHECK(resumed.finished_now == 1);
  CHECK(resumed.already_finished == study.runs.size() - 1);
  CHECK(test::folder_files(out) == reference());
}

TEST_CASE("run_study: fsync-ed publication gives the same bytes", "[study]") {
  const fs::path out = fresh_folder("sync");
  StudyRunSettings settings;
  settings.out = out;
  settings.sync = true;
  const std::atomic<bool> stop{false};
  CHECK(run_study(test::hand_study(), settings, stop).finished_now ==
        test::hand_study().runs.size());
  CHECK(test::folder_files(out) == reference());
}

TEST_CASE("run_study: results do not depend on the number of threads", "[study]") {
  const fs::path out = fresh_folder("jobs2");
  const StudyRunOutcome outcome = run(test::hand_study(), out, 2);
  CHECK(outcome.finished_now == test::hand_study().runs.size());
  CHECK(outcome.persistence_seconds > 0.0);
  CHECK(test::folder_files(out) == reference());
}

TEST_CASE("run_study: the union of shards is the unsharded study, byte for byte", "[study]") {
  const Study study = test::hand_study();
  const fs::path out = fresh_folder("shards");
  // Shard 1 comes first: its stage-1 runs wait for sources that shards 2 and 3 have not run yet.
  const StudyRunOutcome first = run(study, out, 1, 1, 3);
  CHECK(first.waiting > 0);
  CHECK(first.remaining == first.waiting);
  CHECK_FALSE(first.stopped);
  CHECK(run(study, out, 1, 2, 3).finished_now > 0);
  CHECK(run(study, out, 2, 3, 3).finished_now > 0);
  const StudyRunOutcome last = run(study, out, 1, 1, 3);
  CHECK(last.finished_now == first.waiting);
  CHECK(last.waiting == 0);
  CHECK(test::folder_files(out) == reference());
}

TEST_CASE("run_study: a stop abandons running runs without output, a resume completes", "[study]") {
  const Study study = test::hand_study();
  SECTION("stopped before the start: nothing is run") {
    const fs::path out = fresh_folder("stopped_first");
    StudyRunSettings settings;
    settings.out = out;
    const std::atomic<bool> stop{true};
    const StudyRunOutcome outcome = run_study(study, settings, stop);
    CHECK(outcome.stopped);
    CHECK(outcome.finished_now == 0);
    CHECK(outcome.remaining == study.runs.size());
    CHECK(fs::is_empty(out / "runs"));
  }
  SECTION("stopped after the first run: the other thread's run is abandoned") {
    const fs::path out = fresh_folder("stopped_later");
    StudyRunSettings settings;
    settings.out = out;
    settings.jobs = 2;
    std::atomic<bool> stop{false};
    const StudyRunOutcome outcome = run_study(study, settings, stop, [&](const StudyProgress& p) {
      if (p.runs_done >= 1) stop.store(true);
    });
    CHECK(outcome.stopped);
    CHECK(outcome.finished_now >= 1);
    CHECK(outcome.finished_now < study.runs.size());
    CHECK(outcome.remaining == study.runs.size() - outcome.finished_now);
    CHECK(temporaries(out) == 0);
    // What is there is complete and final.
    for (const auto& [name, content] : test::folder_files(out)) {
      REQUIRE(reference().count(name) == 1);
      CHECK(reference().at(name) == content);
    }
    const StudyRunOutcome resumed = run(study, out);
    CHECK(resumed.finished_now == outcome.remaining);
    CHECK(test::folder_files(out) == reference());
  }
}

TEST_CASE("run_study: bad settings and folders fail before any work", "[study]") {
  const Study study = test::hand_study();
  const std::atomic<bool> stop{false};
  const fs::path out = fresh_folder("bad");
  StudyRunSettings settings;
  settings.out = out;
  settings.shard = 4;
  settings.shards = 3;
  const SettingsError shard =
      test::expect_throw<SettingsError>([&] { run_study(study, settings, stop); });
  CHECK(shard.setting() == "StudyRunSettings::shard");
  CHECK(shard.problem() == "must be in [1, 3], got 4");
  settings.shard = 1;
  settings.stage = 2;
  CHECK(test::expect_throw<SettingsError>([&] { run_study(study, settings, stop); }).setting() ==
        "StudyRunSettings::stage");
  settings.stage.reset();
  settings.jobs = 0;
  CHECK(test::expect_throw<SettingsError>([&] { run_study(study, settings, stop); }).setting() ==
        "StudyRunSettings::jobs");
  CHECK_FALSE(fs::exists(out));

  settings.jobs = 1;
  settings.out = "/proc/rmdp-no-study";
  CHECK_THROWS_AS(run_study(study, settings, stop), Error);

  // A source run of another study that is not there.
  Study external = study;
  for (RunSpec& spec : external.runs)
    for (SourceRun& source : spec.sources) source.results = out / "elsewhere";
  settings.out = out;
  const Error missing = test::expect_throw<Error>([&] { run_study(external, settings, stop); });
  CHECK_THAT(missing.what(), Catch::Contains("which is not there: run that study first") &&
                                 Catch::Contains("elsewhere"));
  CHECK_FALSE(fs::exists(out / "study.json"));
}

TEST_CASE("run_study: runs that differ only in explore_all each get their own abstraction",
          "[study][explore]") {
  // The runner builds one abstraction per task and abstraction settings; if explore_all were not
  // part of that key, both parts below would share one and learn bit for bit alike.
  Study study = test::hand_study(1, 12);
  std::erase_if(study.runs, [](const RunSpec& r) { return r.part != "s2l"; });
  std::erase_if(study.parts, [](const StudyPart& p) { return p.name != "s2l"; });
  study.parts.push_back({"s2l_all", Algorithm::s2l, {}, std::nullopt});
  const std::size_t n = study.runs.size();
  for (std::size_t i = 0; i < n; ++i) {
    RunSpec all = study.runs[i];
    all.part = "s2l_all";
    all.id = "fff" + all.id.substr(3);
    all.abstraction.explore_all = true;
    all.save_abstract_policy = false;
    study.runs[i].save_abstract_policy = false;
    study.runs.push_back(all);
  }
  const fs::path out = fresh_folder("explore_all");
  REQUIRE(run(study, out).finished_now == 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path own = out / "runs" / study.runs[i].id, all = out / "runs" / study.runs[n + i].id;
    CHECK(test::read_text(own / "episodes.csv") != test::read_text(all / "episodes.csv"));
    const auto abstraction = [](const fs::path& dir) {
      return nlohmann::json::parse(test::read_text(dir / "run.json"))["settings"]["abstraction"];
    };
    CHECK(abstraction(own)["explore_all"] == false);
    CHECK(abstraction(all)["explore_all"] == true);
    CHECK(abstraction(all)["explore_except"] == nlohmann::json::array());
  }
  fs::remove_all(out);
}

TEST_CASE("run_study: numbers in an experiment file's tasks set number and count parameters",
          "[study][parameters]") {
  // TOML numbers become the strings the domain's task assignment reads: n = 3 is "3", slip = 0.5
  // is "0.5"; the count decides the number of cells and so of states.
  const fs::path dir = fresh_folder("number-parameters");
  fs::create_directories(dir);
  std::ofstream(dir / "slippery.rmdp") << R"(domain slippery;
type cell;
parameter n : count = 4;
parameter slip : number = 0.25;
constants { c1..c{n} : cell; }
fluent at(cell);
action right;
kb {|
succ_cell(A, B) :- param(n, N), between(2, N, J), I is J - 1,
                   atom_concat(c, I, A), atom_concat(c, J, B).
|}
action right {
  pre {| at(C), succ_cell(C, D) |}
  outcome 1 - slip { add at(D); del at(C); }
  outcome slip { }
}
goal {| param(n, N), atom_concat(c, N, Last), at(Last) |};
initial { 1: at(c1); }
)";
  std::ofstream(dir / "study.toml") << R"([experiment]
name = "slip"
runs = 1
episodes = 2
[[domain]]
file = "slippery.rmdp"
tasks = { n = [3, 5], slip = 0.5 }
[[algorithm]]
name = "concrete"
algorithm = "sarsa"
max_steps = 5
)";
  const Study study = read_experiment_file(dir / "study.toml");
  REQUIRE(study.tasks.size() == 2);
  CHECK(study.tasks[1].parameters == Assignments{{"n", "5"}, {"slip", "0.5"}});
  const StudyRunOutcome outcome = run(study, dir / "out");
  REQUIRE(outcome.finished_now == 2);
  std::map<std::string, std::size_t> states;
  for (const RunSpec& spec : study.runs) {
    std::ifstream in(dir / "out" / "runs" / spec.id / "run.json");
    const auto j = nlohmann::json::parse(in);
    states[j["task"]["parameters"]["n"].get<std::string>()] = j["results"]["states"];
    CHECK(j["task"]["parameters"]["slip"] == "0.5");
  }
  CHECK(states == std::map<std::string, std::size_t>{{"3", 3}, {"5", 5}});
}
