// The experiment runner: results independent of the number of threads, evaluation schedule,
// settings validation, stopping on request, and the CSV/JSON outputs.

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <sys/stat.h>
#include <unistd.h>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/experiment/output.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
namespace fs = std::filesystem;

namespace {

const domain::CompiledTask& keys_doors() {
  static const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp"));
  return task;
}

std::string csv_of(const experiment::ExperimentResult& r) {
  std::ostringstream out;
  experiment::write_episodes_csv(out, r);
  return out.str();
}

}  // namespace

TEST_CASE("every algorithm gives the same CSV bytes on 1 and 2 threads",
          "[experiment][determinism]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  for (const experiment::Algorithm algorithm :
       {experiment::Algorithm::sarsa, experiment::Algorithm::active, experiment::Algorithm::passive,
        experiment::Algorithm::s2l}) {
    const char* name = experiment::to_string(algorithm);
    experiment::ExperimentSettings s;
    s.algorithm = algorithm;
    s.episodes = 60;
    s.runs = 5;
    s.seed = 99;
    s.eval_every = 20;
    INFO(name << ", seed " << s.seed);
    s.jobs = 1;
    const std::string one = csv_of(experiment::run_experiment(a, s));
    s.jobs = 2;
    const std::string two = csv_of(experiment::run_experiment(a, s));
    CHECK(one == two);
    s.seed = 100;
    CHECK(csv_of(experiment::run_experiment(a, s)) != one);  // the seed matters
  }
}

TEST_CASE("runs split by first_run, or run one by one, equal one experiment",
          "[experiment][determinism]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  for (const experiment::Algorithm algorithm :
       {experiment::Algorithm::sarsa, experiment::Algorithm::active, experiment::Algorithm::passive,
        experiment::Algorithm::s2l}) {
    INFO(experiment::to_string(algorithm));
    experiment::ExperimentSettings s;
    s.algorithm = algorithm;
    s.episodes = 40;
    s.runs = 5;
    s.seed = 17;
    s.eval_every = 10;
    const experiment::ExperimentResult whole = experiment::run_experiment(a, s);
    experiment::ExperimentResult parts;
    for (const auto& [first, count] : {std::pair<std::size_t, std::size_t>{0, 2}, {2, 3}}) {
      s.first_run = first;
      s.runs = count;
      experiment::ExperimentResult part = experiment::run_experiment(a, s);
      for (experiment::RunResult& run : part.runs) parts.runs.push_back(std::move(run));
    }
    CHECK(csv_of(parts) == csv_of(whole));
    experiment::ExperimentResult single;
    for (std::size_t r = 0; r < 5; ++r) {
      std::optional<experiment::RunResult> run = experiment::run_one(a, s, {}, r);
      REQUIRE(run);
      CHECK(run->run == r);
      single.runs.push_back(std::move(*run));
    }
    CHECK(csv_of(single) == csv_of(whole));
    REQUIRE(whole.optimal_value);
    CHECK(experiment::optimal_value(a) == *whole.optimal_value);
  }
}

TEST_CASE("run_one stops when asked, after the episode that asked", "[experiment]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.episodes = 50;
  std::size_t episodes = 0;
  const std::optional<experiment::RunResult> run = experiment::run_one(
      a, s, {}, 0, [&] { return episodes == 7; }, [&] { ++episodes; });
  CHECK_FALSE(run);
  CHECK(episodes == 7);
  CHECK(experiment::run_one(a, s, {}, 0, [] { return false; }).has_value());
}

namespace {

// K of "experiment stopped on request after K of N episodes", or -1.
long stopped_after(const std::string& message, std::size_t total) {
  const std::string head = "experiment stopped on request after ";
  const std::string tail = " of " + std::to_string(total) + " episodes";
  if (message.rfind(head, 0) != 0 || message.size() < head.size() + tail.size() ||
      message.compare(message.size() - tail.size(), tail.size(), tail) != 0)
    return -1;
  return std::stol(message.substr(head.size(), message.size() - head.size() - tail.size()));
}

bool same_q(const learn::QFunction& a, const learn::QFunction& b) {
  return a.num_states() == b.num_states() && a.num_entries() == b.num_entries() &&
         std::memcmp(a.data(), b.data(), a.num_entries() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("run_experiment stops when asked, after the current episode of every worker",
          "[experiment][stop]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.episodes = 50;
  s.runs = 4;
  for (const std::size_t jobs : {std::size_t{1}, std::size_t{2}}) {
    INFO("jobs = " << jobs);
    s.jobs = jobs;
    std::atomic<std::size_t> calls{0};
    std::string message;
    try {
      (void)experiment::run_experiment(a, s, {}, {}, [&] { return ++calls >= 30; });
      FAIL("the experiment was not stopped");
    } catch (const Stopped& e) {
      message = e.what();
    }
    const long episodes = stopped_after(message, 200);
    INFO(message);
    if (jobs == 1) {
      CHECK(episodes == 30);
      CHECK(calls.load() == 30);  // never asked again once it said stop
    } else {
      // The other worker ends after the episode it was running.
      CHECK(episodes >= 30);
      CHECK(episodes <= 31);
      CHECK(calls.load() <= 31);
    }
  }
}

TEST_CASE("a stop that never asks to stop leaves the experiment's result bit for bit",
          "[experiment][stop]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  for (const experiment::Algorithm algorithm :
       {experiment::Algorithm::sarsa, experiment::Algorithm::s2l}) {
    experiment::ExperimentSettings s;
    s.algorithm = algorithm;
    s.episodes = 40;
    s.runs = 3;
    s.eval_every = 10;
    for (const std::size_t jobs : {std::size_t{1}, std::size_t{2}}) {
      INFO(experiment::to_string(algorithm) << ", jobs = " << jobs);
      s.jobs = jobs;
      const experiment::ExperimentResult plain = experiment::run_experiment(a, s);
      std::atomic<std::size_t> calls{0};
      const experiment::ExperimentResult asked = experiment::run_experiment(a, s, {}, {}, [&] {
        ++calls;
        return false;
      });
      CHECK(calls.load() == 120);  // after every episode
      CHECK(csv_of(asked) == csv_of(plain));
      REQUIRE(asked.runs.size() == plain.runs.size());
      for (std::size_t r = 0; r < plain.runs.size(); ++r) {
        CHECK(same_q(asked.runs[r].concrete_q, plain.runs[r].concrete_q));
        CHECK(same_q(asked.runs[r].abstract_q, plain.runs[r].abstract_q));
        CHECK(asked.runs[r].policy_values == plain.runs[r].policy_values);
        CHECK(asked.runs[r].policy_counts == plain.runs[r].policy_counts);
      }
      CHECK(asked.optimal_value == plain.optimal_value);
    }
  }
}

TEST_CASE("an exception of the stop callback ends the experiment and reaches the caller",
          "[experiment][stop]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.episodes = 1000;
  s.runs = 4;
  s.jobs = 2;
  std::atomic<std::size_t> calls{0};
  std::string message;
  try {
    (void)experiment::run_experiment(a, s, {}, {}, [&]() -> bool {
      if (++calls == 10) throw std::runtime_error("KeyboardInterrupt");
      return false;
    });
    FAIL("the exception was lost");
  } catch (const Error& e) {
    FAIL("the exception was replaced: " << e.what());
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  CHECK(message == "KeyboardInterrupt");
  // The other worker goes on until the exception has reached run_experiment's handler, which may
  // take milliseconds (the first exception of a process), but ends long before the runs would.
  CHECK(calls.load() < 2000);
}

TEST_CASE("run_one refuses bad learner settings as run_experiment does, before any episode",
          "[experiment]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  std::size_t episodes = 0;
  const auto setting_of = [&](const experiment::ExperimentSettings& settings) -> std::string {
    try {
      (void)experiment::run_one(a, settings, {}, 0, {}, [&] { ++episodes; });
    } catch (const SettingsError& e) {
      return e.setting();
    }
    return "accepted";
  };
  experiment::ExperimentSettings s;
  s.parameters.initial_temperature = std::numeric_limits<double>::quiet_NaN();
  CHECK(setting_of(s) == "S2lParameters::initial_temperature");
  s = {};
  s.parameters.temperature_step = std::numeric_limits<double>::infinity();
  CHECK(setting_of(s) == "S2lParameters::temperature_step");
  s = {};
  s.algorithm = experiment::Algorithm::active;
  s.parameters.sarsa.epsilon = 1.5;
  CHECK(setting_of(s) == "SarsaLambdaParameters::epsilon");
  CHECK(episodes == 0);
}

TEST_CASE("evaluation after the first, every k-th and the last episode, and V* once",
          "[experiment][evaluation]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.algorithm = experiment::Algorithm::passive;
  s.episodes = 25;
  s.eval_every = 10;
  const experiment::ExperimentResult r = experiment::run_experiment(a, s);
  REQUIRE(r.runs.size() == 1);
  REQUIRE(r.optimal_value);
  REQUIRE(r.runs[0].episodes.size() == 25);
  for (const agents::EpisodeStatistics& e : r.runs[0].episodes) {
    const bool expected = e.episode == 0 || e.episode == 9 || e.episode == 19 || e.episode == 24;
    INFO("episode " << e.episode);
    CHECK(!std::isnan(e.concrete_value) == expected);
    CHECK(!std::isnan(e.abstract_value) == expected);
    if (expected) CHECK(e.concrete_value <= *r.optimal_value + 1e-9);
  }
  s.eval_every = 0;
  CHECK_FALSE(experiment::run_experiment(a, s).optimal_value);
}

TEST_CASE("a max-steps setting truncates episodes", "[experiment]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.algorithm = experiment::Algorithm::sarsa;
  s.episodes = 30;
  s.max_steps = 3;
  const experiment::ExperimentResult result = experiment::run_experiment(a, s);
  REQUIRE(result.runs.size() == 1);
  REQUIRE(result.runs[0].episodes.size() == 30);
  std::size_t truncated = 0;
  for (const agents::EpisodeStatistics& e : result.runs[0].episodes) {
    CHECK(e.steps <= 3);
    CHECK((e.goal_reached || e.truncated));
    truncated += e.truncated && e.steps == 3;
  }
  CHECK(truncated > 0);  // three steps do not reach the goal from every start
}

TEST_CASE("bad experiment settings are rejected before any run", "[experiment]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  // Named as settings, by the field of the struct that declares them: the library knows nothing
  // of the command line.
  const auto setting_of = [&](const experiment::ExperimentSettings& settings,
                              const std::vector<agents::PastPolicy>& past = {}) -> std::string {
    try {
      experiment::run_experiment(a, settings, past);
    } catch (const SettingsError& e) {
      return e.setting();
    }
    return "accepted";
  };
  s.episodes = 0;
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    "ExperimentSettings::episodes must be at least 1, got 0");
  s = {};
  s.runs = 0;
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    "ExperimentSettings::runs must be at least 1, got 0");
  s = {};
  s.jobs = 0;
  CHECK(setting_of(s) == "ExperimentSettings::jobs");
  s = {};
  s.max_steps = 0;
  CHECK(setting_of(s) == "ExperimentSettings::max_steps");
  s = {};
  s.parameters.sarsa.initial_q = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    "SarsaLambdaParameters::initial_q must be finite, got inf");
  // Results that cannot fit are refused up front with the estimate, not by std::bad_alloc later.
  s = {};
  s.runs = 100'000'000;
  s.episodes = 1'000'000'000'000;
  CHECK(setting_of(s) == "ExperimentSettings::memory_budget");
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    Catch::Contains("(the machine's memory) is less than the results of runs x "
                                    "episodes = 100000000 x 1000000000000 would take (about "));
  s = {};
  s.episodes = 1000;
  s.memory_budget = 1000;
  CHECK(experiment::estimated_result_bytes(s, a) > 1000 * sizeof(agents::EpisodeStatistics));
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    Catch::StartsWith("ExperimentSettings::memory_budget of 1000 bytes is less "
                                      "than the results of runs x episodes = 1 x 1000"));
  s = {};
  s.parameters.sarsa.epsilon = 1.5;
  CHECK(setting_of(s) == "SarsaLambdaParameters::epsilon");
  s = {};
  s.parameters.initial_temperature = std::numeric_limits<double>::quiet_NaN();
  CHECK(setting_of(s) == "S2lParameters::initial_temperature");
  s = {};
  s.algorithm = experiment::Algorithm::sarsa;
  std::vector<agents::PastPolicy> past{agents::PastPolicy(
      "p", std::vector<std::vector<abstraction::AbstractActionId>>(a.num_abstract_states()),
      a.num_abstract_actions())};
  CHECK_THROWS_WITH(experiment::run_experiment(a, s, past),
                    "ExperimentSettings::algorithm must be s2l to reuse past policies, got sarsa");
  s.algorithm = experiment::Algorithm::s2l;
  s.episodes = 2;
  CHECK(setting_of(s, past) == "accepted");
}

TEST_CASE("the outputs: CSV rows per run x episode, a summary, written atomically",
          "[experiment][output]") {
  const abstraction::Abstraction a = abstraction::abstract_task(keys_doors());
  experiment::ExperimentSettings s;
  s.episodes = 10;
  s.runs = 3;
  s.eval_every = 5;
  s.seed = 18446744073709551557ull;  // above 2^53: a double would lose its last digits
  const experiment::ExperimentResult r = experiment::run_experiment(a, s);
  const fs::path dir =
      fs::temp_directory_path() / ("rmdp-experiment-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  experiment::ExperimentContext context;
  context.domain = "keys_doors";
  context.tool_version = "9.8.7";
  context.horizon = a.model().horizon();
  experiment::write_results(dir, r, s, context);
  std::ifstream csv(dir / "episodes.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line == experiment::episodes_csv_header);
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == 30);
  std::ifstream summary(dir / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  CHECK_THAT(text.str(), Catch::Contains("\"algorithm\": \"s2l\"") &&
                             Catch::Contains("\"usage_shares\"") &&
                             Catch::Contains("\"seed\": \"18446744073709551557\""));
  // The cap that applied (the model's H, max_steps being unset) and the tool's version by name.
  CHECK_THAT(text.str(), Catch::Contains("\"max_steps\": " + std::to_string(a.model().horizon())) &&
                             Catch::Contains("\"rmdp_version\": \"9.8.7\"") &&
                             !Catch::Contains("\"version\""));
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
  }
  CHECK(files == 2);
  fs::remove_all(dir);
  // A folder that cannot be created is an error naming it.
  CHECK_THROWS_WITH(experiment::write_results("/proc/no-such/dir", r, s, context),
                    Catch::Contains("/proc/no-such/dir"));
  CHECK_THROWS_WITH(experiment::check_results_folder("/proc/no-such/dir"),
                    Catch::Contains("/proc/no-such/dir"));
  // A FIFO where summary.json goes is found before the experiment, not by blocking after it.
  fs::create_directories(dir);
  REQUIRE(::mkfifo((dir / "summary.json").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(experiment::check_results_folder(dir),
                    Catch::EndsWith("it is a FIFO, not a regular file"));
  CHECK_THROWS_WITH(experiment::write_results(dir, r, s, context),
                    Catch::EndsWith("it is a FIFO, not a regular file"));
  CHECK(fs::is_fifo(dir / "summary.json"));
  CHECK_FALSE(fs::exists(dir / "episodes.csv"));
  fs::remove_all(dir);
}

TEST_CASE("the learners' discount is the model's unless ExperimentSettings::discount is set",
          "[experiment][defaults]") {
  // The corridor's gamma is 0.9, not the 0.95 of SarsaLambdaParameters' default.
  const fs::path file = test::write_domain("experiment-discount", test::corridor_domain());
  const domain::CompiledTask task = domain::compile(domain::load_domain(file.string()));
  REQUIRE(task.model.discount() == 0.9);
  const abstraction::Abstraction a = abstraction::abstract_task(task);

  experiment::ExperimentSettings s;
  CHECK_FALSE(s.discount.has_value());
  const experiment::ExperimentSettings e = experiment::effective_settings(s, task.model, 0);
  CHECK(e.discount == 0.9);
  CHECK(e.parameters.sarsa.discount == 0.9);
  CHECK(e.parameters.initial_temperature == 0.0);
  CHECK(experiment::effective_settings(s, task.model, 1).parameters.initial_temperature == 10.0);

  s.episodes = 30;
  s.seed = 5;
  const std::string by_default = csv_of(experiment::run_experiment(a, s));
  s.discount = 0.9;
  CHECK(csv_of(experiment::run_experiment(a, s)) == by_default);
  s.discount = 0.95;
  CHECK(csv_of(experiment::run_experiment(a, s)) != by_default);
  CHECK(experiment::effective_settings(s, task.model, 0).parameters.sarsa.discount == 0.95);

  s.discount = 1.0;
  CHECK_THROWS_WITH(experiment::run_experiment(a, s),
                    "ExperimentSettings::discount must be in [0, 1), got 1");
}
