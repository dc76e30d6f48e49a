// `rmdp run` killed with SIGKILL at ten pseudo-random moments of a sweep and resumed each time:
// after every kill each run folder is complete and final, and the last resume leaves the folder
// byte for byte as one uninterrupted run does (provenance.json aside, which records the date).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/folder_files.hpp"
#include "support/test_support.hpp"

extern char** environ;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const fs::path experiment_file =
    fs::path(RMDP_SOURCE_DIR) / "tests" / "5_applications" / "cli" / "data" / "sweep.toml";

/// Starts `rmdp run EXPERIMENT -o OUT -j 2`, its output to OUT.log.
pid_t start_run(const fs::path& out) {
  const std::string log = out.string() + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // A few seconds of work in all, so that the kills fall inside runs and between them.
  std::vector<std::string> words{
      RMDP_EXECUTABLE, "run",   experiment_file.string(),    "-o",    out.string(),       "-j", "2",
      "--no-progress", "--set", "experiment.episodes=12000", "--set", "experiment.runs=4"};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(error == 0);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return status;
}

/// Every run folder there is complete and equal to the reference's; no other file is.
void check_complete(const fs::path& out, const std::map<std::string, std::string>& reference) {
  if (!fs::exists(out / "runs")) return;
  for (const auto& entry : fs::directory_iterator(out / "runs")) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".tmp-")) continue;  // being published when the process died
    INFO("run folder " << name);
    REQUIRE(fs::is_regular_file(entry.path() / "run.json"));
    const auto run = nlohmann::json::parse(rmdp::test::read_text(entry.path() / "run.json"));
    std::size_t files = 1;
    for (const std::string file : run["files"]) {
      REQUIRE(fs::is_regular_file(entry.path() / file));
      ++files;
    }
    CHECK(std::distance(fs::directory_iterator(entry.path()), fs::directory_iterator()) ==
          static_cast<long>(files));
    // provenance.json is complete JSON too (parse throws otherwise).
    CHECK(nlohmann::json::parse(rmdp::test::read_text(entry.path() / "provenance.json"))
              .contains("command"));
  }
  for (const auto& [file, content] : rmdp::test::folder_files(out)) {
    if (file.find("/.tmp-") != std::string::npos || file.ends_with(".log")) continue;
    INFO("file " << file);
    REQUIRE(reference.count(file) == 1);
    CHECK(reference.at(file) == content);
  }
}

}  // namespace

TEST_CASE("rmdp run survives SIGKILL at any moment and resumes to the same bytes", "[cli][run]") {
  const fs::path work = fs::temp_directory_path() / ("rmdp-run-kill-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);

  const Clock::time_point begin = Clock::now();
  const int reference_status = wait_for(start_run(work / "reference"));
  const double sweep_seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  REQUIRE(WIFEXITED(reference_status));
  REQUIRE(WEXITSTATUS(reference_status) == 0);
  const auto reference = rmdp::test::folder_files(work / "reference");

  // Ten moments spread over the sweep's work: each restarted process is killed after the work
  // between two moments (and its start-up), so the kills fall all through the sweep.
  std::mt19937 random(20261217);
  std::uniform_real_distribution<double> moment(0.0, sweep_seconds);
  std::vector<double> moments(10);
  for (double& m : moments) m = moment(random);
  std::sort(moments.begin(), moments.end());
  const fs::path out = work / "killed";
  std::size_t killed = 0;
  double previous = 0.0;
  for (std::size_t k = 0; k < moments.size(); ++k) {
    const pid_t pid = start_run(out);
    std::this_thread::sleep_for(std::chrono::duration<double>(0.05 + moments[k] - previous));
    previous = moments[k];
    ::kill(pid, SIGKILL);
    const int status = wait_for(pid);
    killed += WIFSIGNALED(status) ? 1 : 0;
    INFO("kill " << k << " after " << moments[k] << " s of a " << sweep_seconds << " s sweep");
    check_complete(out, reference);
  }
  // Most kills must have hit a running process, or this test tests nothing.
  CHECK(killed >= 5);

  const int final_status = wait_for(start_run(out));
  REQUIRE(WIFEXITED(final_status));
  CHECK(WEXITSTATUS(final_status) == 0);
  fs::remove(out.string() + ".log");
  auto final_files = rmdp::test::folder_files(out);
  CHECK(final_files == reference);
  fs::remove_all(work);
}
