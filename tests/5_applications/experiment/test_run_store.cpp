// Run folders appear whole or not at all; study.json is written once and compared on resume;
// temporaries of dead processes are removed.

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/run_store.hpp"
#include "support/hand_study.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace rmdp;
using namespace rmdp::experiment;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rmdp-run-store-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

/// A pid that no process has: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

std::string this_host() {
  char buffer[256] = {};
  ::gethostname(buffer, sizeof buffer - 1);
  return buffer;
}

}  // namespace

TEST_CASE("publish_run: the folder appears with every file, no temporary stays", "[run_store]") {
  const fs::path out = fresh_folder("publish");
  fs::create_directories(out / "runs");
  const bool sync = GENERATE(false, true);
  fs::remove_all(out / "runs");
  fs::create_directories(out / "runs");
  REQUIRE(publish_run(out, "00000000000000aa",
                      {{"episodes.csv", "a,b\n1,2\n"}, {"run.json", "{}\n"}}, sync));
  CHECK(run_is_finished(out, "00000000000000aa"));
  CHECK(test::read_text(out / "runs" / "00000000000000aa" / "episodes.csv") == "a,b\n1,2\n");
  CHECK(test::read_text(out / "runs" / "00000000000000aa" / "run.json") == "{}\n");
  CHECK(entries(out / "runs") == 1);

  // The same run published again (another process got there first) leaves the folder as it is.
  CHECK_FALSE(publish_run(out, "00000000000000aa", {{"run.json", "other\n"}}, sync));
  CHECK(test::read_text(out / "runs" / "00000000000000aa" / "run.json") == "{}\n");
  CHECK(entries(out / "runs") == 1);
}

TEST_CASE("publish_run: a file that fails leaves neither the folder nor a temporary",
          "[run_store]") {
  const fs::path out = fresh_folder("publish_fails");
  fs::create_directories(out / "runs");
  // A file that cannot be created (its folder does not exist) after one that was written.
  const RunFile failing{"no-such-folder/run.json", "{}\n"};
  const Error e = test::expect_throw<Error>([&] {
    publish_run(out, "00000000000000bb", {{"episodes.csv", "x\n"}, failing}, false);
  });
  CHECK_THAT(e.what(), Catch::Contains("cannot create") && Catch::Contains("no-such-folder"));
  CHECK_FALSE(run_is_finished(out, "00000000000000bb"));
  CHECK(entries(out / "runs") == 0);
}

TEST_CASE("remove_stale_run_temporaries: only dead processes' of this host", "[run_store]") {
  const fs::path out = fresh_folder("stale");
  const fs::path runs = out / "runs";
  const std::string host = this_host();
  const fs::path dead =
      runs / (".tmp-00000000000000cc-" + host + "-" + std::to_string(dead_pid()) + "-0");
  const fs::path alive =
      runs / (".tmp-00000000000000cd-" + host + "-" + std::to_string(::getpid()) + "-3");
  const fs::path elsewhere =
      runs / (".tmp-00000000000000ce-other-host-" + std::to_string(dead_pid()) + "-1");
  const fs::path run = runs / "00000000000000cf";
  for (const fs::path& p : {dead, alive, elsewhere, run}) fs::create_directories(p);
  std::ofstream(dead / "episodes.csv") << "half";
  CHECK(remove_stale_run_temporaries(out) == 1);
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(alive));
  CHECK(fs::exists(elsewhere));  // another machine's process may still be writing it
  CHECK(fs::exists(run));
}

TEST_CASE("study_manifest_json: name, seed as digits, tasks, parts, runs", "[run_store]") {
  experiment::Study study = test::hand_study();
  study.seed = 18446744073709551615ull;
  const auto j = nlohmann::json::parse(study_manifest_json(study));
  CHECK(j["format"] == "rmdp-study");
  CHECK(j["format_version"] == 2);
  CHECK(j["name"] == "hand");
  CHECK(j["seed"] == "18446744073709551615");
  CHECK(j["resolved"]["runs"] == 2);
  REQUIRE(j["tasks"].size() == 2);
  CHECK(j["tasks"][1]["parameters"]["goal"] == "c34");
  CHECK(j["parts"][2]["transfer"]["from"] == "s2l");
  CHECK(j["parts"][2]["transfer"]["tasks"] == "others");
  CHECK(j["parts"][0]["transfer"].is_null());
  REQUIRE(j["runs"].size() == study.runs.size());
  CHECK(j["runs"][study.runs.size() - 1]["stage"] == 1);
  CHECK(j["runs"][0]["id"] == study.runs[0].id);
}

TEST_CASE("check_study_folder: another or a changed study is refused unless new", "[run_store]") {
  const fs::path out = fresh_folder("check");
  const experiment::Study study = test::hand_study();
  check_study_folder(study, out, false);  // empty: fine
  open_study_folder(study, out);
  const std::string manifest = test::read_text(out / "study.json");
  CHECK(manifest == study_manifest_json(study));
  check_study_folder(study, out, false);  // the same study: fine

  experiment::Study other = study;
  other.name = "other";
  const Error e = test::expect_throw<Error>([&] { check_study_folder(other, out, false); });
  CHECK_THAT(e.what(), Catch::Contains("holds the study \"hand\", not \"other\"") &&
                           Catch::Contains("(StudyRunSettings::new_study)"));

  const experiment::Study changed = test::hand_study(3);
  const Error c = test::expect_throw<Error>([&] { check_study_folder(changed, out, false); });
  CHECK_THAT(c.what(),
             Catch::Contains("before the experiment changed (") && Catch::Contains("runs"));
  CHECK(test::read_text(out / "study.json") == manifest);  // nothing lost

  check_study_folder(changed, out, true);
  open_study_folder(changed, out);
  CHECK(test::read_text(out / "study.json") == study_manifest_json(changed));
}

TEST_CASE("check_study_folder: unwritable folders and foreign files fail first", "[run_store]") {
  const experiment::Study study = test::hand_study();
  const Error e =
      test::expect_throw<Error>([&] { check_study_folder(study, "/proc/rmdp-no-study", false); });
  CHECK_THAT(e.what(), Catch::Contains("/proc/rmdp-no-study"));

  const fs::path out = fresh_folder("foreign");
  std::ofstream(out / "study.json") << "{\"format\": \"something else\"}";
  const Error f = test::expect_throw<Error>([&] { check_study_folder(study, out, false); });
  CHECK_THAT(f.what(), Catch::Contains("not a study's manifest"));

  const fs::path file_runs = fresh_folder("runs_file");
  std::ofstream(file_runs / "runs") << "x";
  CHECK_THROWS_AS(check_study_folder(study, file_runs, false), Error);
}

TEST_CASE("run_folder_complete: run.json and every file it lists, none empty", "[run_store]") {
  const fs::path out = fresh_folder("complete");
  fs::create_directories(out / "runs");
  const std::string record = "{\"files\": [\"episodes.csv\"]}\n";
  publish_run(out, "00000000000000d1", {{"episodes.csv", "x\n"}, {"run.json", record}}, false);
  CHECK(run_folder_complete(out, "00000000000000d1"));
  // What a power loss can leave: renamed folders whose files were never written back.
  publish_run(out, "00000000000000d2", {{"episodes.csv", ""}, {"run.json", record}}, false);
  CHECK_FALSE(run_folder_complete(out, "00000000000000d2"));
  publish_run(out, "00000000000000d3", {{"episodes.csv", "x\n"}, {"run.json", ""}}, false);
  CHECK_FALSE(run_folder_complete(out, "00000000000000d3"));
  publish_run(out, "00000000000000d4", {{"run.json", record}}, false);
  CHECK_FALSE(run_folder_complete(out, "00000000000000d4"));
  remove_run_folder(out, "00000000000000d2");
  CHECK_FALSE(run_is_finished(out, "00000000000000d2"));
  CHECK(entries(out / "runs") == 3);
}
