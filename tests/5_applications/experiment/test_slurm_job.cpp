// SLURM job scripts and their submission. The scripts' text is checked here, and their shell
// line is run by bash with a recording stand-in for rmdp; submission runs a fake sbatch on PATH
// that records its arguments. A real cluster runs them in the slurm.study test (tests/slurm/).
#include "rmdp/5_applications/experiment/slurm_job.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using rmdp::experiment::SlurmJobSettings;
using rmdp::experiment::submit_slurm_scripts;
using rmdp::experiment::write_slurm_scripts;

namespace {

// A fresh folder per test case whose name holds a space and both quotes, as users' paths may.
struct Scratch {
  fs::path path;
  explicit Scratch(const std::string& name)
      : path(fs::temp_directory_path() /
             ("rmdp slurm 'test\" " + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// A word for bash, single-quoted.
std::string shell_word(const std::string& word) {
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

void write_executable(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  fs::permissions(path, fs::perms::owner_all);
}

SlurmJobSettings settings_in(const fs::path& dir) {
  SlurmJobSettings s;
  s.rmdp = dir / "bin dir" / "rmdp";
  s.experiment_file = dir / "my study.toml";
  s.out = dir / "results 50%";
  s.shards = 3;
  s.stages = 2;
  s.jobs = 2;
  s.sbatch_options = {"--partition=debug", "--comment=two words"};
  return s;
}

// PATH with `dir` first, restored when the test case ends.
struct PathFirst {
  std::string old;
  explicit PathFirst(const fs::path& dir) {
    const char* path = std::getenv("PATH");
    old = path ? path : "";
    ::setenv("PATH", (dir.string() + ":" + old).c_str(), 1);
  }
  ~PathFirst() { ::setenv("PATH", old.c_str(), 1); }
};

// Records each call as its arguments, one per line, then a line "--"; prints the next job id
// (101, 102, ...). Call REFUSE (a number) is refused the way sbatch refuses a bad partition.
std::string fake_sbatch(const fs::path& log, int refuse = 0, const std::string& id_suffix = "") {
  return "#!/bin/bash\n"
         "log=" +
         shell_word(log.string()) +
         "\n"
         "for a in \"$@\"; do printf '%s\\n' \"$a\" >> \"$log\"; done\n"
         "echo -- >> \"$log\"\n"
         "n=$(grep -c '^--$' \"$log\")\n"
         "if [ \"$n\" = " +
         std::to_string(refuse) +
         " ]; then echo 'sbatch: error: Batch job submission failed: Invalid partition name "
         "specified' >&2; exit 1; fi\n"
         "echo \"$((100 + n))" +
         id_suffix + "\"\n";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (const char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("write_slurm_scripts writes one job array per stage, one array task per shard") {
  Scratch dir("scripts");
  const SlurmJobSettings s = settings_in(dir.path);
  const auto scripts = write_slurm_scripts(s);
  REQUIRE(scripts == std::vector<fs::path>{s.out / "slurm" / "stage0.sbatch",
                                           s.out / "slurm" / "stage1.sbatch"});
  // sbatch reads #SBATCH words itself: a word with a space, quote or '#' goes in double quotes,
  // with `"` and `\` escaped; '%' of the path is "%%" in --output.
  const std::string tmp = fs::temp_directory_path().string();
  const std::string out_sbatch =
      tmp + "/rmdp slurm 'test\\\" scripts-" + std::to_string(::getpid()) + "/results 50%%";
  const std::string expected_directives =
      "#SBATCH --job-name=\"rmdp-my study-stage1\"\n"
      "#SBATCH --array=1-3\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=2\n"
      "#SBATCH --output=\"" +
      out_sbatch +
      "/slurm/stage1-%A_%a.out\"\n"
      "#SBATCH --kill-on-invalid-dep=yes\n"
      "#SBATCH --partition=debug\n"
      "#SBATCH \"--comment=two words\"\n"
      "set -eu\n";
  const std::string text = rmdp::test::read_text(scripts[1]);
  CHECK(text.rfind("#!/bin/bash\n", 0) == 0);
  CHECK(text.find(expected_directives) != std::string::npos);
  // The shell line's words, single-quoted (a quote inside closed, escaped and reopened).
  const std::string q = "'\\''";
  const std::string base =
      tmp + "/rmdp slurm " + q + "test\" scripts-" + std::to_string(::getpid());
  const std::string expected_exec = "exec '" + base + "/bin dir/rmdp' run '" + base +
                                    "/my study.toml' --output '" + base +
                                    "/results 50%' --shard \"${SLURM_ARRAY_TASK_ID}/3\" --stage 1 "
                                    "--jobs 2\n";
  CHECK(text.substr(text.size() - expected_exec.size()) == expected_exec);
  CHECK(rmdp::test::read_text(scripts[0]).find("--stage 0 --jobs 2\n") != std::string::npos);
  CHECK(rmdp::test::read_text(scripts[0]).find("/slurm/stage0-%A_%a.out\"\n") != std::string::npos);
}

TEST_CASE("An array task's script runs rmdp with its shard, stage, paths and overrides unchanged") {
  Scratch dir("exec");
  SlurmJobSettings s = settings_in(dir.path);
  fs::create_directories(s.rmdp.parent_path());
  const fs::path args = dir.path / "args.txt";
  write_executable(s.rmdp, "#!/bin/bash\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > " +
                               shell_word(args.string()) + "\n");
  // A TOML string with a quote, a space and a line break in it, as a user's --set may hold.
  s.run_arguments = {"--set", "experiment.name=\"it's a\nstudy\""};
  const auto scripts = write_slurm_scripts(s);
  // As slurmd starts an array task: bash on the script, the task's index in the environment.
  REQUIRE(std::system(("SLURM_ARRAY_TASK_ID=2 bash " + shell_word(scripts[1].string())).c_str()) ==
          0);
  CHECK(lines_of(rmdp::test::read_text(args)) ==
        std::vector<std::string>{"run", s.experiment_file.string(), "--output", s.out.string(),
                                 "--shard", "2/3", "--stage", "1", "--jobs", "2", "--set",
                                 "experiment.name=\"it's a", "study\""});
}

TEST_CASE("write_slurm_scripts names the setting it cannot use") {
  Scratch dir("settings");
  const auto problem = [&](SlurmJobSettings s) {
    const auto e = rmdp::test::expect_throw<rmdp::SettingsError>([&] { write_slurm_scripts(s); });
    return std::string(e.what());
  };
  SlurmJobSettings s = settings_in(dir.path);
  s.shards = 0;
  CHECK(problem(s) == "SlurmJobSettings::shards must be at least 1, got 0");
  s = settings_in(dir.path);
  s.stages = 0;
  CHECK(problem(s) == "SlurmJobSettings::stages must be at least 1, got 0");
  s = settings_in(dir.path);
  s.jobs = 0;
  CHECK(problem(s) == "SlurmJobSettings::jobs must be at least 1, got 0");
  s = settings_in(dir.path);
  s.out = "results";
  CHECK(problem(s) == "SlurmJobSettings::out must be an absolute path, got \"results\"");
  s = settings_in(dir.path);
  s.rmdp = "";
  CHECK(problem(s) == "SlurmJobSettings::rmdp must not be empty");
  s = settings_in(dir.path);
  s.experiment_file = dir.path / "a\nb.toml";
  CHECK(problem(s).rfind("SlurmJobSettings::experiment_file must not contain a line break", 0) ==
        0);
  s = settings_in(dir.path);
  s.out = dir.path / "a\\b";
  CHECK(problem(s).rfind("SlurmJobSettings::out must not contain a backslash", 0) == 0);
  s = settings_in(dir.path);
  s.sbatch_options = {"partition=debug"};
  CHECK(problem(s) ==
        "SlurmJobSettings::sbatch_options must each be one sbatch option starting with '-', got "
        "\"partition=debug\"");
  s.sbatch_options = {"--time=1\nrm -rf /"};
  CHECK(problem(s).rfind("SlurmJobSettings::sbatch_options must each be one sbatch option", 0) ==
        0);
  // Nothing was written for settings that were refused.
  CHECK_FALSE(fs::exists(settings_in(dir.path).out));
}

TEST_CASE("submit_slurm_scripts chains the stages with afterok dependencies, in order") {
  Scratch dir("submit");
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  const fs::path log = dir.path / "sbatch.log";
  write_executable(bin / "sbatch", fake_sbatch(log));
  const auto scripts = write_slurm_scripts(settings_in(dir.path));
  std::vector<fs::path> three = {scripts[0], scripts[1], scripts[1]};
  PathFirst path(bin);
  const auto ids = submit_slurm_scripts(three);
  CHECK(ids == std::vector<std::string>{"101", "102", "103"});
  CHECK(lines_of(rmdp::test::read_text(log)) ==
        std::vector<std::string>{"--parsable", scripts[0].string(), "--", "--parsable",
                                 "--dependency=afterok:101", scripts[1].string(), "--",
                                 "--parsable", "--dependency=afterok:102", scripts[1].string(),
                                 "--"});
}

// --parsable prints "ID;CLUSTER" on a cluster of a federation.
TEST_CASE("submit_slurm_scripts reads a job id followed by a cluster name") {
  Scratch dir("cluster");
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  write_executable(bin / "my-sbatch", fake_sbatch(dir.path / "log", 0, ";cluster1"));
  const auto scripts = write_slurm_scripts(settings_in(dir.path));
  CHECK(submit_slurm_scripts(scripts, (bin / "my-sbatch").string()) ==
        std::vector<std::string>{"101", "102"});
}

TEST_CASE("submit_slurm_scripts reports a refused script with sbatch's message") {
  Scratch dir("refused");
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  write_executable(bin / "sbatch", fake_sbatch(dir.path / "log", 2));
  const auto scripts = write_slurm_scripts(settings_in(dir.path));
  PathFirst path(bin);
  const auto e = rmdp::test::expect_throw<rmdp::Error>([&] { submit_slurm_scripts(scripts); });
  CHECK(std::string(e.what()) ==
        "sbatch refused \"" + scripts[1].string() +
            "\" (exit status 1): sbatch: error: Batch job submission failed: Invalid partition "
            "name specified (already submitted: job 101 for stage0.sbatch)");
}

TEST_CASE("submit_slurm_scripts refuses output that is not a job id") {
  Scratch dir("noid");
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  write_executable(bin / "sbatch", "#!/bin/bash\necho 'Submitted batch job'\n");
  const auto scripts = write_slurm_scripts(settings_in(dir.path));
  PathFirst path(bin);
  const auto e = rmdp::test::expect_throw<rmdp::Error>([&] { submit_slurm_scripts(scripts); });
  CHECK(std::string(e.what()) ==
        "sbatch printed no job id for \"" + scripts[0].string() + "\": \"Submitted batch job\"");
}

TEST_CASE("A missing sbatch is reported as such") {
  Scratch dir("missing");
  const fs::path empty = dir.path / "empty";
  fs::create_directories(empty);
  const auto scripts = write_slurm_scripts(settings_in(dir.path));
  {
    const char* old = std::getenv("PATH");
    const std::string saved = old ? old : "";
    ::setenv("PATH", empty.c_str(), 1);
    const auto e = rmdp::test::expect_throw<rmdp::Error>([&] { submit_slurm_scripts(scripts); });
    ::setenv("PATH", saved.c_str(), 1);
    CHECK(std::string(e.what()) == "sbatch not found on PATH");
  }
  const auto e = rmdp::test::expect_throw<rmdp::Error>(
      [&] { submit_slurm_scripts(scripts, (empty / "sbatch").string()); });
  CHECK(std::string(e.what()) == (empty / "sbatch").string() + " not found");
}
