// The paper-scale navigation study (examples/navigation/navigation.toml) run two ways in one
// process, interleaved (reference, study, reference, ...):
//   (a) the reference loop, as the purpose-built reproduction program ran it: run_experiment per
//       task and learner on J threads, then S2L-RL with reuse per task and run, its past policies
//       made from the source runs' final Q_ab in memory (policy records bound to the target), and
//       nothing written;
//   (b) experiment::run_study into a fresh temporary folder: every run persisted as its folder.
// Both compile the tasks themselves. Prints each repetition's wall times, the median ratio (b)/(a)
// (target <= 1.05) and persistence_seconds / wall of (b) (target <= 5%). Pin it for stable numbers:
//   taskset -c 1 rmdp_experiment_bench --jobs 1
// --scale S multiplies the runs and episodes (0.1: 3 runs x 100 episodes) for quick runs.

#include <malloc.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "rmdp/5_applications/experiment/study.hpp"
#include "rmdp/5_applications/experiment/study_runner.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"

namespace {

namespace fs = std::filesystem;
using rmdp::experiment::ExperimentResult;
using rmdp::experiment::ExperimentSettings;
using rmdp::experiment::RunResult;
using rmdp::experiment::RunSpec;
using rmdp::experiment::Study;

// The process's CPU time: both sides run one after the other in this process, so it counts
// exactly their work (all threads), and not the time other processes take the pinned core.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// The compiled tasks and their abstractions (one abstraction setting per task in this study).
struct Tasks {
  std::vector<std::unique_ptr<rmdp::domain::CompiledTask>> compiled;
  std::vector<std::unique_ptr<rmdp::abstraction::Abstraction>> abstraction;
};

// Compiled as run_study compiles them, each in a confined child (this process never starts
// Prolog, which a confined compile requires).
Tasks compile_tasks(const Study& study) {
  Tasks t;
  for (const rmdp::experiment::StudyTask& task : study.tasks) {
    const rmdp::domain::TaskAssignment assignment(task.parameters.begin(), task.parameters.end());
    t.compiled.push_back(std::make_unique<rmdp::domain::CompiledTask>(
        rmdp::domain::compile_file_confined(task.domain_file.string(), assignment).task));
  }
  t.abstraction.resize(study.tasks.size());
  for (const RunSpec& run : study.runs)
    if (!t.abstraction[run.task])
      t.abstraction[run.task] = std::make_unique<rmdp::abstraction::Abstraction>(
          rmdp::abstraction::abstract_task(*t.compiled[run.task], run.abstraction));
  return t;
}

ExperimentSettings settings_of(const RunSpec& run, const Tasks& tasks) {
  ExperimentSettings s = run.settings;
  if (!run.discount_from_task) s.discount = run.settings.parameters.sarsa.discount;
  (void)tasks;  // the task's discount is run_experiment's default
  return s;
}

// (a): stage-0 runs as one run_experiment per part and task (consecutive run numbers), the
// transfer runs one experiment each on `jobs` threads with past policies bound from memory.
std::size_t reference_loop(const Study& study, std::size_t jobs) {
  const Tasks tasks = compile_tasks(study);
  std::map<std::string, RunResult> results;  // by run id
  std::vector<const RunSpec*> transfer_runs;
  for (std::size_t i = 0; i < study.runs.size();) {
    const RunSpec& first = study.runs[i];
    if (!first.sources.empty()) {
      transfer_runs.push_back(&first);
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < study.runs.size() && study.runs[end].part == first.part &&
           study.runs[end].task == first.task && study.runs[end].swept == first.swept &&
           study.runs[end].run == study.runs[end - 1].run + 1 && study.runs[end].sources.empty())
      ++end;
    ExperimentSettings s = settings_of(first, tasks);
    s.first_run = first.run;
    s.runs = end - i;
    s.jobs = jobs;
    ExperimentResult r = rmdp::experiment::run_experiment(*tasks.abstraction[first.task], s);
    for (std::size_t k = i; k < end; ++k) results[study.runs[k].id] = std::move(r.runs[k - i]);
    i = end;
  }
  // Policy records of the source runs, made once each, as the program made them.
  std::map<std::string, rmdp::transfer::AbstractPolicyRecord> records;
  for (const RunSpec* run : transfer_runs)
    for (const rmdp::experiment::SourceRun& source : run->sources)
      if (!records.count(source.id)) {
        const rmdp::domain::CompiledTask& task = *tasks.compiled[source.task];
        records.emplace(source.id,
                        rmdp::transfer::make_policy_record(*tasks.abstraction[source.task],
                                                           results.at(source.id).abstract_q,
                                                           task.domain_name, task.parameters));
      }
  std::vector<RunResult> transferred(transfer_runs.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < transfer_runs.size();) {
        const RunSpec& run = *transfer_runs[i];
        const rmdp::abstraction::Abstraction& target = *tasks.abstraction[run.task];
        std::vector<rmdp::agents::PastPolicy> past;
        for (const rmdp::experiment::SourceRun& source : run.sources)
          past.push_back(rmdp::transfer::bind_past_policy(records.at(source.id), target,
                                                          tasks.compiled[run.task]->domain_name,
                                                          source.id)
                             .policy);
        ExperimentSettings s = settings_of(run, tasks);
        s.first_run = run.run;
        s.runs = 1;
        s.jobs = 1;
        transferred[i] = std::move(rmdp::experiment::run_experiment(target, s, past).runs.front());
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t j = 0; j < std::min(jobs, transfer_runs.size()); ++j)
      pool.emplace_back(worker);
  }
  if (failure) std::rethrow_exception(failure);
  return results.size() + transferred.size();
}

// The first run whose stored episodes differ from the reference's, or "" when all agree.
std::string compare_with_reference(const Study& study, const fs::path& folder, std::size_t jobs) {
  const Tasks tasks = compile_tasks(study);
  const rmdp::experiment::StoredStudy stored = rmdp::experiment::load_stored_study(folder);
  std::map<std::string, const rmdp::experiment::StoredRun*> by_id;
  for (const auto& run : stored.runs) by_id[run.id] = &run;
  for (const RunSpec& run : study.runs) {
    if (!run.sources.empty()) continue;  // the stage-0 runs suffice to catch a different seeding
    ExperimentSettings s = settings_of(run, tasks);
    s.first_run = run.run;
    s.runs = 1;
    s.jobs = jobs;
    const RunResult r =
        rmdp::experiment::run_experiment(*tasks.abstraction[run.task], s).runs.front();
    const auto found = by_id.find(run.id);
    if (found == by_id.end()) return run.id + " (missing)";
    const auto& e = found->second->episodes;
    if (e.size() != r.episodes.size()) return run.id;
    for (std::size_t k = 0; k < e.size(); ++k)
      if (e[k].steps != r.episodes[k].steps ||
          e[k].discounted_return != r.episodes[k].discounted_return)
        return run.id;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The navigation study: the reference loop against run_study (wall time, persistence)"};
  std::string experiment = RMDP_SOURCE_DIR "/examples/navigation/navigation.toml";
  std::size_t jobs = 1, repetitions = 3;
  double scale = 1.0;
  std::string tmp = fs::temp_directory_path().string();
  bool check = false;
  app.add_option("--experiment", experiment, "the experiment file")->capture_default_str();
  app.add_option("--jobs", jobs, "threads of both sides")->check(CLI::Range(1, 256));
  app.add_option("--repetitions", repetitions, "timed repetitions per side (interleaved)")
      ->check(CLI::PositiveNumber);
  app.add_option("--scale", scale, "multiply the runs and episodes (at least 1 of each)")
      ->check(CLI::Range(1e-6, 1.0));
  app.add_option("--tmp", tmp, "where the study folders go (removed after each repetition)")
      ->capture_default_str();
  app.add_flag("--check", check,
               "before timing, check that run_study's stored episodes equal the reference's");
  CLI11_PARSE(app, argc, argv);
  // As the rmdp program and the reproduction program did: freed memory of the exact evaluations
  // stays in the process instead of being returned by madvise (docs/performance.md, "The malloc
  // tuning"), so both sides are measured as they run.
  ::mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  ::mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);

  try {
    std::vector<rmdp::experiment::ExperimentOverride> overrides;
    if (scale < 1.0) {
      const Study full = rmdp::experiment::read_experiment_file(experiment);
      std::size_t runs = 0, episodes = 0;
      for (const RunSpec& run : full.runs) {
        runs = std::max(runs, run.run + 1);
        episodes = std::max(episodes, run.settings.episodes);
      }
      auto scaled = [&](std::size_t n) {
        return std::to_string(std::max<std::size_t>(
            1, static_cast<std::size_t>(std::lround(scale * static_cast<double>(n)))));
      };
      overrides = {{"experiment.runs", scaled(runs)}, {"experiment.episodes", scaled(episodes)}};
    }
    const Study study = rmdp::experiment::read_experiment_file(experiment, overrides);
    std::printf("study %s: %zu runs, jobs %zu, scale %g\n", study.name.c_str(), study.runs.size(),
                jobs, scale);
    const std::atomic<bool> stop{false};
    std::vector<double> reference, studied, ratio, persistence, cpu_ratio;
    for (std::size_t rep = 0; rep < repetitions; ++rep) {
      const double a0 = rmdp::bench::now_seconds(true), a0_cpu = cpu_seconds();
      const std::size_t n = reference_loop(study, jobs);
      const double a = rmdp::bench::now_seconds(true) - a0, a_cpu = cpu_seconds() - a0_cpu;

      const fs::path out = fs::path(tmp) / ("rmdp-experiment-bench-" + std::to_string(::getpid()) +
                                            "-" + std::to_string(rep));
      fs::remove_all(out);
      rmdp::experiment::StudyRunSettings settings;
      settings.out = out;
      settings.jobs = jobs;
      settings.command = "rmdp_experiment_bench";
      const double b0 = rmdp::bench::now_seconds(true), b0_cpu = cpu_seconds();
      const rmdp::experiment::StudyRunOutcome outcome =
          rmdp::experiment::run_study(study, settings, stop);
      const double b = rmdp::bench::now_seconds(true) - b0, b_cpu = cpu_seconds() - b0_cpu;
      if (outcome.finished_now != n)
        throw std::runtime_error("run_study finished " + std::to_string(outcome.finished_now) +
                                 " runs, the reference " + std::to_string(n));
      if (check && rep == 0) {
        const std::string differs = compare_with_reference(study, out, jobs);
        if (!differs.empty()) throw std::runtime_error("run " + differs + " differs");
        std::printf("check: the stored episodes of every stage-0 run equal the reference's\n");
      }
      fs::remove_all(out);
      reference.push_back(a);
      studied.push_back(b);
      ratio.push_back(b / a);
      persistence.push_back(outcome.persistence_seconds / b);
      cpu_ratio.push_back(b_cpu / a_cpu);
      std::printf(
          "repetition %zu: reference %.2f s (CPU %.2f s), run_study %.2f s (CPU %.2f s, "
          "persistence %.3f s), ratio %.3f (CPU %.3f)\n",
          rep + 1, a, a_cpu, b, b_cpu, outcome.persistence_seconds, b / a, b_cpu / a_cpu);
      std::fflush(stdout);
    }
    std::printf("median: reference %.2f s, run_study %.2f s\n", median(reference), median(studied));
    std::printf("persistence / wall (median): %.2f%% (target <= 5%%)\n",
                100.0 * median(persistence));
    std::printf("CPU-time ratio run_study / reference (median): %.3f\n", median(cpu_ratio));
    std::printf("wall-time ratio run_study / reference (median): %.3f (target <= 1.05)\n",
                median(ratio));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
