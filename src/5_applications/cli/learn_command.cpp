// `rmdp learn FILE [--task NAME=VALUE ...] --algo sarsa|active|passive|s2l [--episodes K]
// [--max-steps H] [--runs R] [--seed N] [-j J] [--eval-every k] [-o DIR] [learning
// parameters] [abstraction flags]`: runs the learners of Algorithms 1-4 on a task (docs/cli.md).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "abstraction_options.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "progress_line.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/version.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/experiment/output.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

// Beyond these the learners' arithmetic (Q updates, the softmax of tau * W) leaves the doubles.
constexpr double max_initial_q = 1e12;
constexpr double max_temperature = 1e6;

// The --algo names; CLI11 admits only these.
constexpr std::pair<std::string_view, experiment::Algorithm> kAlgorithms[] = {
    {"sarsa", experiment::Algorithm::sarsa},
    {"active", experiment::Algorithm::active},
    {"passive", experiment::Algorithm::passive},
    {"s2l", experiment::Algorithm::s2l},
};

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const auto& [name, algorithm] : kAlgorithms) names.emplace_back(name);
  return names;
}

experiment::Algorithm algorithm_named(std::string_view name) {
  for (const auto& [known, algorithm] : kAlgorithms)
    if (known == name) return algorithm;
  throw Error("--algo: unknown algorithm \"" + std::string(name) +
              "\": expected sarsa, active, passive or s2l");
}

/// The pattern with every "{run}" replaced by `run`.
std::string expand_run(const std::string& pattern, std::size_t run) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at; (at = pattern.find("{run}", from)) != std::string::npos; from = at + 5)
    out += pattern.substr(from, at - from) + std::to_string(run);
  return out + pattern.substr(from);
}

/// The files --save-abstract-policy writes: one per run (named by the run's number) when the name
/// holds {run}, else the first run's.
std::vector<std::string> policy_files(const std::string& pattern, std::size_t first_run,
                                      std::size_t runs) {
  std::vector<std::string> files;
  if (pattern.empty()) return files;
  const bool each = pattern.find("{run}") != std::string::npos;
  for (std::size_t r = 0; r < (each ? runs : 1); ++r)
    files.push_back(expand_run(pattern, first_run + r));
  return files;
}

struct LearnCommandOptions {
  TaskOptions task;
  AbstractionOptions abstraction;
  std::string algorithm;
  std::size_t episodes = 1000;
  std::optional<std::size_t> max_steps;
  std::size_t runs = 1;
  std::size_t first_run = 0;
  std::uint64_t seed = 1;
  std::size_t jobs = 1;
  std::size_t eval_every = 0;
  std::string output;
  std::vector<std::string> reuse;
  std::string save_abstract_policy;
  double epsilon = 0.2;
  double learning_rate = 0.05;
  std::optional<double> discount;
  double trace_decay = 0.9;
  double trace_cutoff = 1e-4;
  double initial_q = 0.0;
  std::optional<double> initial_temperature;
  double temperature_step = 0.05;
  bool progress = false;
  bool no_progress = false;
};

/// Progress: runs done, episodes per second, ETA.
void show_progress(ProgressLine& line, const experiment::Progress& p) {
  const bool last = p.runs_done == p.runs_total;
  if (!line.due(last)) return;
  const double rate =
      p.elapsed_seconds > 0 ? static_cast<double>(p.episodes_done) / p.elapsed_seconds : 0.0;
  const double eta =
      rate > 0 ? static_cast<double>(p.episodes_total - p.episodes_done) / rate : 0.0;
  char text[160];
  std::snprintf(text, sizeof text, "rmdp learn: runs %zu/%zu, %.0f episodes/s, ETA %.0f s   ",
                p.runs_done, p.runs_total, rate, eta);
  line.show(text, last);
}

void print_summary(std::ostream& out, const experiment::ExperimentResult& result,
                   const experiment::ExperimentSettings& settings,
                   const abstraction::Abstraction& a) {
  std::size_t episodes = 0, goals = 0, fallbacks = 0, absent = 0;
  double discounted = 0.0;
  std::size_t usage[3] = {0, 0, 0};
  for (const experiment::RunResult& run : result.runs)
    for (const agents::EpisodeStatistics& e : run.episodes) {
      ++episodes;
      goals += e.goal_reached;
      fallbacks += e.grounding_fallbacks;
      absent += e.absent_fallbacks;
      discounted += e.discounted_return;
      ++usage[static_cast<int>(e.policy)];
    }
  const double n = static_cast<double>(episodes);
  out << experiment::to_string(settings.algorithm) << ": " << settings.runs << " run(s) x "
      << settings.episodes << " episodes on |S| = " << a.num_states()
      << ", |S_ab| = " << a.num_abstract_states() << ", |A_ab| = " << a.num_abstract_actions()
      << "\n";
  out << "  mean discounted return per episode " << discounted / n << ", goal reached in "
      << 100.0 * static_cast<double>(goals) / n << "% of the episodes\n";
  if (settings.algorithm == experiment::Algorithm::s2l)
    out << "  policy usage: concrete " << 100.0 * static_cast<double>(usage[0]) / n
        << "%, abstract " << 100.0 * static_cast<double>(usage[1]) / n << "%, past "
        << 100.0 * static_cast<double>(usage[2]) / n << "%\n";
  if (settings.algorithm != experiment::Algorithm::sarsa)
    out << "  grounding fallbacks " << fallbacks
        << (absent ? ", unknown-σ fallbacks " + std::to_string(absent) : "") << "\n";
  if (result.optimal_value) {
    double concrete = 0.0, abstract = 0.0;
    std::size_t cn = 0, an = 0;
    for (const experiment::RunResult& run : result.runs) {
      const agents::EpisodeStatistics& last = run.episodes.back();
      if (!std::isnan(last.concrete_value)) concrete += last.concrete_value, ++cn;
      if (!std::isnan(last.abstract_value)) abstract += last.abstract_value, ++an;
    }
    out << "  V* = " << *result.optimal_value;
    if (cn) out << ", final V(greedy concrete) = " << concrete / static_cast<double>(cn);
    if (an) out << ", final V(greedy abstract, grounded) = " << abstract / static_cast<double>(an);
    out << "\n";
  }
  out << "  " << result.total_steps() << " steps in " << result.wall_seconds << " s\n";
}

// Everything that can be known from the command line is checked before the compilation and the
// learning: a bad path must not cost the results. Returns the policy files to save.
std::vector<std::string> check_before_learning(const LearnCommandOptions& o) {
  check_result_size("--runs", o.runs, "--episodes", o.episodes, sizeof(agents::EpisodeStatistics));
  for (const std::string& file : o.reuse) check_input_file_flag("--reuse", file);
  if (!o.output.empty()) {
    try {
      experiment::check_results_folder(o.output);
    } catch (const Error& e) {
      throw Error(std::string("--output: ") + e.what());
    }
  }
  const std::vector<std::string> save_files =
      policy_files(o.save_abstract_policy, o.first_run, o.runs);
  for (const std::string& file : save_files) {
    // A policy inside the --output folder, which write_results creates first, is checked as that
    // folder.
    const std::filesystem::path folder =
        std::filesystem::path(file).parent_path().lexically_normal();
    std::error_code ec;
    if (!o.output.empty() && !std::filesystem::exists(folder, ec) &&
        folder == std::filesystem::path(o.output).lexically_normal())
      check_output_folder_flag("--save-abstract-policy", folder);
    else
      check_output_file_flag("--save-abstract-policy", file);
  }
  return save_files;
}

// The learner's settings from the flags; without --discount and --tau0 the library's defaults
// (the model's discount, the paper's tau0).
experiment::ExperimentSettings experiment_settings(const LearnCommandOptions& o,
                                                   experiment::Algorithm algorithm) {
  experiment::ExperimentSettings settings;
  settings.algorithm = algorithm;
  learn::SarsaLambdaParameters& p = settings.parameters.sarsa;
  p.epsilon = o.epsilon;
  p.learning_rate = o.learning_rate;
  settings.discount = o.discount;
  p.trace_decay = o.trace_decay;
  p.trace_cutoff = o.trace_cutoff;
  p.initial_q = o.initial_q;
  settings.parameters.initial_temperature = o.initial_temperature;
  settings.parameters.temperature_step = o.temperature_step;
  settings.episodes = o.episodes;
  settings.max_steps = o.max_steps;
  settings.runs = o.runs;
  settings.first_run = o.first_run;
  settings.seed = o.seed;
  settings.jobs = o.jobs;
  settings.eval_every = o.eval_every;
  return settings;
}

int run_learn(const LearnCommandOptions& o) {
  try {
    const abstraction::AbstractionSettings abstraction_settings = settings_of(o.abstraction);
    const experiment::Algorithm algorithm = algorithm_named(o.algorithm);
    const std::vector<std::string> save_files = check_before_learning(o);
    // --discount is the learner's; a PPDDL task, which states none, takes it as its own too.
    TaskOptions task_options = o.task;
    if (domain::is_ppddl_file(task_options.file) && o.discount) task_options.discount = o.discount;
    const LoadedTask loaded = load_and_compile(task_options);
    const abstraction::Abstraction a =
        abstraction::abstract_task(loaded.task, abstraction_settings);

    const std::vector<std::filesystem::path> reuse_files(o.reuse.begin(), o.reuse.end());
    const std::vector<agents::PastPolicy> bound =
        transfer::load_past_policies(reuse_files, a, loaded.task.domain_name);
    // As the summary records them.
    const experiment::ExperimentSettings settings = experiment::effective_settings(
        experiment_settings(o, algorithm), loaded.task.model, bound.size());

    const bool progress = !o.no_progress && (o.progress || ::isatty(STDERR_FILENO) == 1);
    ProgressLine line(progress);
    if (progress) end_progress_line_on_signals();
    const experiment::ExperimentResult result = experiment::run_experiment(
        a, settings, bound, [&line](const experiment::Progress& pr) { show_progress(line, pr); });
    line.end();

    if (!o.output.empty()) {
      experiment::ExperimentContext context;
      context.tool_version = rmdp::version();
      context.domain_file = o.task.file;
      context.domain = loaded.task.domain_name;
      context.task = loaded.task.parameters;
      context.abstraction = abstraction_settings;
      context.num_states = a.num_states();
      context.num_abstract_states = a.num_abstract_states();
      context.num_abstract_actions = a.num_abstract_actions();
      context.horizon = loaded.task.model.horizon();
      for (const agents::PastPolicy& past_policy : bound)
        context.past_policies.push_back(past_policy.label());
      experiment::write_results(o.output, result, settings, context);
    }
    for (std::size_t r = 0; r < save_files.size(); ++r) {
      transfer::save_policy_file(
          transfer::make_policy_record(a, result.runs[r].abstract_q, loaded.task.domain_name,
                                       loaded.task.parameters),
          save_files[r]);
      std::cout << "wrote abstract policy " << save_files[r] << "\n";
    }
    print_summary(std::cout, result, settings, a);
    for (const agents::PastPolicy& past_policy : bound)
      std::cout << "  past policy " << past_policy.label() << ": knows "
                << past_policy.known_states() << " of " << a.num_abstract_states()
                << " abstract states\n";
    if (!o.output.empty())
      std::cout << "  wrote " << o.output << "/episodes.csv and " << o.output << "/summary.json\n";
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_learn_command(CLI::App& parent) {
  auto o = std::make_shared<LearnCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "learn",
      "Learn on a task with Sarsa(λ), active or passive abstraction, or S2L-RL (Algorithms 1-4)");
  add_task_options(*app, o->task, /*discount_flag=*/false);
  app->add_option("--algo", o->algorithm, "sarsa (Algorithm 1), active (2), passive (3) or s2l (4)")
      ->required()
      ->check(CLI::IsMember(algorithm_names()));
  app->add_option("--episodes", o->episodes, "Episodes per run, K (default 1000)")
      ->check(count_in(1));
  app->add_option("--max-steps", o->max_steps,
                  "Steps per episode at most, H (default: the task's horizon)")
      ->check(count_in(1));
  app->add_option("--runs", o->runs, "Independent runs, R (default 1)")->check(count_in(1));
  app->add_option("--first-run", o->first_run,
                  "Number of the first run: runs N .. N+R-1, seeded as in one longer experiment, "
                  "so parts with consecutive first runs equal it (default 0)")
      ->check(count_in(0));
  app->add_option("--seed", o->seed,
                  "Master seed in [0, 2^64 - 1]; run r uses a seed derived from it (default 1)")
      ->check(seed_value());
  app->add_option("-j,--jobs", o->jobs,
                  "Threads, at most " + std::to_string(max_jobs) +
                      "; results do not depend on it (default 1)")
      ->check(jobs_value());
  app->add_option("--eval-every", o->eval_every,
                  "Exact V^π of the greedy policies after the first and every k-th episode "
                  "(default 0 = never)")
      ->check(count_in(0));
  app->add_option("-o,--output", o->output,
                  "Write DIR/episodes.csv and DIR/summary.json (published together)")
      ->type_name("DIR")
      ->check(non_empty_path());
  add_removed_flag(*app, "--out", "-o/--output");
  app->add_option(
         "--reuse", o->reuse,
         "Abstract policy files of other tasks of the domain, reused as S2L-RL's past policies")
      ->check(non_empty_path());
  app->add_option("--save-abstract-policy", o->save_abstract_policy,
                  "Save the learned abstract policy and Q_ab (docs/policy-files.md); every {run} "
                  "in the name is "
                  "replaced by the run's number and saves every run")
      ->check(non_empty_path());
  app->add_option("--epsilon", o->epsilon, "Exploration ε (default 0.2)")->check(real_in(0.0, 1.0));
  app->add_option("--learning-rate", o->learning_rate, "Learning rate μ (default 0.05)")
      ->check(real_in(0.0, 1.0));
  app->add_option("--discount", o->discount,
                  "Discount γ in [0, 1) (default: the task's, 0.95 in the paper)")
      ->check(real_in(0.0, 1.0, End::closed, End::open));
  app->add_option("--lambda", o->trace_decay, "Trace decay λ (default 0.9)")
      ->check(real_in(0.0, 1.0));
  app->add_option("--trace-cutoff", o->trace_cutoff,
                  "Traces below this are dropped, at most 1e-4 (default 1e-4)")
      ->check(real_in(0.0, 1e-4));
  app->add_option("--initial-q", o->initial_q,
                  "Q_0 of every pair, |Q_0| <= 1e12 (default 0, the paper's)")
      ->check(real_in(-max_initial_q, max_initial_q));
  app->add_option(
         "--tau0", o->initial_temperature,
         "S2L-RL's initial temperature τ in [0, 1e6] (default: 10 with --reuse, else 0, as in "
         "the paper)")
      ->check(real_in(0.0, max_temperature));
  app->add_option("--delta-tau", o->temperature_step,
                  "S2L-RL's temperature step Δτ in [0, 1e6] (default 0.05)")
      ->check(real_in(0.0, max_temperature));
  add_abstraction_options(*app, o->abstraction);
  CLI::Option* progress = app->add_flag("--progress", o->progress,
                                        "Show progress on stderr even when it is not a terminal");
  app->add_flag("--no-progress", o->no_progress, "Never show progress")->excludes(progress);
  // Flags that only some learners use: given with another, the command line is contradictory.
  app->callback([o] {
    if (!o->reuse.empty() && o->algorithm != "s2l")
      throw CLI::ValidationError("--reuse",
                                 "needs --algo s2l (past policies are S2L-RL's, Algorithm 4)");
    if (!o->save_abstract_policy.empty() && o->algorithm == "sarsa")
      throw CLI::ValidationError(
          "--save-abstract-policy",
          "needs an abstract level: --algo active, passive or s2l, not sarsa");
  });
  app->footer(
      "Exit status: 0 on success, 1 on an error in an input (the domain, a policy file) or while "
      "learning or writing, 2 on a bad command line. See docs/cli.md.");
  return {app, [o] { return run_learn(*o); }};
}

}  // namespace rmdp::cli
