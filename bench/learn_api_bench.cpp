// The C++ side of bench/python_learn_bench.py: the learning work that rmdp.learn does, through the
// C++ API. Compiles one task (not timed), then per repetition abstracts it with the default
// settings and calls experiment::run_experiment (timed together, as rmdp.learn given a task does
// both), and prints one line per repetition:
//   seconds WALL cpu CPU steps STEPS library LIBRARY
// WALL is the steady clock, CPU the process's CPU time (all threads), STEPS the experiment's total
// steps (equal to Python's for the same settings: the same work), LIBRARY run_experiment's own wall
// time (ExperimentResult::wall_seconds). With --q-out FILE, the last repetition's final Q tables
// are written to FILE as raw float64 values, run by run: Q (|S| x |A|, row-major; none for active)
// then Q_ab (none for sarsa), for the Python tests to compare with rmdp.learn's bit for bit.
//
//   rmdp_learn_api_bench --domain domains/navigation.rmdp -t goal=4 --algorithm s2l --episodes 2000

#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/2_front_end/domain/load_task.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp.learn's work through the C++ API: seconds per repetition"};
  std::string domain_file = RMDP_SOURCE_DIR "/domains/navigation.rmdp";
  std::vector<std::string> parameters;
  std::string algorithm = "s2l";
  rmdp::experiment::ExperimentSettings settings;
  std::optional<std::size_t> max_steps;
  std::size_t repetitions = 1;
  std::string q_out;
  app.add_option("--domain", domain_file, "Domain file (default: the navigation domain)");
  app.add_option("-t,--task", parameters, "Task parameter NAME=VALUE (repeatable)");
  app.add_option("--algorithm", algorithm, "sarsa, active, passive or s2l (default s2l)")
      ->check(CLI::IsMember({"sarsa", "active", "passive", "s2l"}));
  app.add_option("--episodes", settings.episodes, "Episodes per run (default 1000)");
  app.add_option("--runs", settings.runs, "Runs (default 1)");
  app.add_option("--seed", settings.seed, "Master seed (default 1)");
  app.add_option("--jobs", settings.jobs, "Threads (default 1)");
  app.add_option("--max-steps", max_steps, "Steps per episode at most (default: the horizon)");
  app.add_option("--repetitions", repetitions, "Timed repetitions (default 1)");
  app.add_option("--q-out", q_out, "Write the final Q tables as raw float64 values to this file");
  CLI11_PARSE(app, argc, argv);
  settings.max_steps = max_steps;
  for (const rmdp::experiment::Algorithm a :
       {rmdp::experiment::Algorithm::sarsa, rmdp::experiment::Algorithm::active,
        rmdp::experiment::Algorithm::passive, rmdp::experiment::Algorithm::s2l})
    if (algorithm == rmdp::experiment::to_string(a)) settings.algorithm = a;

  rmdp::domain::TaskSettings task_settings;
  for (const std::string& parameter : parameters) {
    const std::size_t equals = parameter.find('=');
    if (equals == std::string::npos) {
      std::fprintf(stderr, "-t %s: expected NAME=VALUE\n", parameter.c_str());
      return 2;
    }
    task_settings.parameters.emplace_back(parameter.substr(0, equals),
                                          parameter.substr(equals + 1));
  }
  try {
    const rmdp::domain::CompiledFile compiled = rmdp::domain::load_task(domain_file, task_settings);
    for (std::size_t r = 0; r < repetitions; ++r) {
      const double wall_start = wall_seconds();
      const double cpu_start = process_cpu_seconds();
      const rmdp::abstraction::Abstraction abstraction =
          rmdp::abstraction::abstract_task(compiled.task);
      const rmdp::experiment::ExperimentResult result =
          rmdp::experiment::run_experiment(abstraction, settings);
      const double cpu = process_cpu_seconds() - cpu_start;
      const double wall = wall_seconds() - wall_start;
      std::printf("seconds %.6f cpu %.6f steps %zu library %.6f\n", wall, cpu, result.total_steps(),
                  result.wall_seconds);
      std::fflush(stdout);
      if (!q_out.empty() && r + 1 == repetitions) {
        std::ofstream out(q_out, std::ios::binary);
        for (const rmdp::experiment::RunResult& run : result.runs)
          for (const rmdp::learn::QFunction* q : {&run.concrete_q, &run.abstract_q})
            out.write(reinterpret_cast<const char*>(q->data()),
                      static_cast<std::streamsize>(q->num_entries() * sizeof(double)));
        if (!out.flush()) {
          std::fprintf(stderr, "rmdp_learn_api_bench: cannot write %s\n", q_out.c_str());
          return 1;
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmdp_learn_api_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
