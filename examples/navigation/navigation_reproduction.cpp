// The reproduction of the paper's experiments (Sections 3.3 and 5.2, Figures 1, 3 and 4) on the
// shipped robot-navigation domain (domains/navigation.rmdp, docs/navigation.md), in one command:
//
//   rmdp_navigation_reproduction [--runs 30] [--episodes 1000] [--max-steps 500] [--jobs N]
//                                [--seed 1] [--eval-every 5] [--window 10] [--out
//                                results/navigation]
//                                [--goals 4,12,81,95,181] [--no-plots] [--require CLAIM ...]
//
// For every goal (task) and every run: Sarsa(lambda) (the paper's "Concrete"), active abstraction
// (Abs-active), passive abstraction (Abs-passive), S2L-RL without reuse, and S2L-RL with reuse
// whose past policies are the final Q_ab of the S2L-RL-without-reuse run with the same number on
// each of the other tasks (leave-one-out), made into policy records and bound to the target task
// through rmdp::transfer. Writes tidy CSVs of the curves (mean and 95% confidence half-width over
// tasks x runs), summary.json, report.txt and gnuplot figures (SVG and PNG) into --out, each file
// atomically. docs/reproduction.md shows and discusses the results.
//
// Output is a deterministic function of the flags except --jobs (which never changes a number)
// and the wall times. Exit status: 0; 1 on an error (including a missing gnuplot, after the CSVs
// are written; --no-plots skips the figures); 2 when a claim named by --require does not hold;
// CLI11's codes for bad flags.

#include <fcntl.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "flag_checks.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using rmdp::agents::EpisodeStatistics;
using rmdp::agents::PolicyKind;
using rmdp::experiment::ExperimentResult;
using rmdp::experiment::ExperimentSettings;
using rmdp::experiment::RunResult;
using Clock = std::chrono::steady_clock;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The abstraction of every task of the reproduction, in this one place (the report prints it):
// the paper's, i.e. every type abstracted, variant semantics (Section 3.1). A setting that changes
// which abstract actions are explored per abstract state belongs here: on main (after this branch
// forked) that is `settings.explore_by = {"inRoom", "inCorridor"};`, the paper's 8 abstract actions
// per abstract state (Section 5.1).
rmdp::abstraction::AbstractionSettings reproduction_abstraction(
    const std::vector<std::string>& explore_by) {
  rmdp::abstraction::AbstractionSettings settings;
  settings.explore_by =
      explore_by;  // --explore-by (default: none, each sigma explores what its members allow)
  return settings;
}

// S2L-RL's initial temperature without and with reuse (Section 5.2).
constexpr double tau0_without_reuse = 0.0;
constexpr double tau0_with_reuse = 10.0;
// The "first episodes" over which early performance is compared (the paper's claims are about
// "the initial portion of the learning process" and "the first 200 episodes").
constexpr std::size_t early_episodes = 100;
// "The very beginning of the learning process", where past policies are said to guide the agent.
constexpr std::size_t very_early_episodes = 10;
constexpr std::size_t usage_split = 200;

struct Options {
  std::size_t runs = 30;
  std::size_t episodes = 1000;
  std::size_t max_steps = 500;
  std::size_t jobs =
      std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, rmdp::cli::max_jobs);
  std::uint64_t seed = 1;
  std::size_t eval_every = 5;
  std::size_t window = 10;
  std::string out = "results/navigation";
  std::vector<std::string> goals{"4", "12", "81", "95", "181"};
  std::string domain = RMDP_NAVIGATION_DOMAIN;
  std::string plot_scripts = RMDP_NAVIGATION_PLOT_SCRIPTS;
  std::string gnuplot = "gnuplot";
  bool no_plots = false;
  std::vector<std::string> require;
  std::vector<std::string> explore_by;
  std::string command_line;
};

// ---------------------------------------------------------------------------------------------
// Agents and their results.

enum Agent : std::size_t { sarsa, active, passive, s2l, reuse, num_agents };
constexpr std::array<const char*, num_agents> agent_id{"sarsa", "abs_active", "abs_passive", "s2l",
                                                       "s2l_reuse"};
constexpr std::array<const char*, num_agents> agent_title{
    "Sarsa(λ) (Concrete)", "Abs-active", "Abs-passive", "S2L-RL", "S2L-RL with reuse"};

// One task: the compiled goal and its abstraction (which refers to the model, so neither moves).
struct Task {
  std::string goal;
  rmdp::domain::CompiledTask compiled;
  rmdp::abstraction::Abstraction abstraction;
  Task(std::string g, rmdp::domain::CompiledTask c, const std::vector<std::string>& explore_by)
      : goal(std::move(g)),
        compiled(std::move(c)),
        abstraction(
            rmdp::abstraction::abstract_task(compiled, reproduction_abstraction(explore_by))) {}
};

// How one target task's past policies matched it, averaged over runs.
struct BindSummary {
  std::size_t source = 0, target = 0;
  double matched_states = 0.0;  // file entries that are sigmas of the target
  double known_states = 0.0;    // target sigmas with advice
  double dropped_actions = 0.0;
  std::size_t target_states = 0;
  double value = 0.0;  // V^pi on the target of the past policy followed greedily (no epsilon)
};

// What reuse can at best offer a target task t, mean over runs: V* and V^pi of its own S2L-RL
// abstract policy at the end, for comparison with the past policies' values above.
struct TargetSummary {
  double own_abstract_value = 0.0;
};

struct Results {
  // results[agent][task]; for reuse, the runs of the per-run experiments collected in run order.
  std::array<std::vector<ExperimentResult>, num_agents> by_task;
  std::vector<double> optimal_value;  // V* per task
  std::vector<BindSummary> binds;
  std::vector<TargetSummary> targets;
  std::array<double, num_agents> seconds{};
  double compile_seconds = 0.0;
  double total_seconds = 0.0;
  bool sarsa_equals_passive_concrete = false;
  std::vector<std::string> policy_files;

  // The agent's runs over all tasks, task-major: the "150 executions" of the paper.
  std::vector<const RunResult*> runs(Agent a) const {
    std::vector<const RunResult*> out;
    for (const ExperimentResult& r : by_task[a])
      for (const RunResult& run : r.runs) out.push_back(&run);
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// Statistics over runs.

struct Estimate {
  std::size_t n = 0;
  double mean = nan;
  double sd = nan;
  double ci95 = nan;  // 1.96 sd / sqrt(n), the normal approximation over independent runs
};

Estimate estimate(const std::vector<double>& x) {
  Estimate e;
  e.n = x.size();
  if (x.empty()) return e;
  const double n = static_cast<double>(x.size());
  e.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  if (x.size() < 2) {
    e.sd = e.ci95 = 0.0;
    return e;
  }
  double ss = 0.0;
  for (double v : x) ss += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(ss / (n - 1.0));
  e.ci95 = 1.96 * e.sd / std::sqrt(n);
  return e;
}

// Per-run series (runs x points) -> per-point estimates over runs, each run's series first
// averaged over a centred window of `window` points (clipped at both ends).
std::vector<Estimate> curve(const std::vector<std::vector<double>>& series, std::size_t window) {
  if (series.empty()) return {};
  const std::size_t points = series.front().size();
  const std::size_t before = (window - 1) / 2, after = window - 1 - before;
  std::vector<Estimate> out(points);
  std::vector<double> column(series.size());
  for (std::size_t k = 0; k < points; ++k) {
    const std::size_t lo = k >= before ? k - before : 0, hi = std::min(points - 1, k + after);
    for (std::size_t i = 0; i < series.size(); ++i) {
      double sum = 0.0;
      for (std::size_t j = lo; j <= hi; ++j) sum += series[i][j];
      column[i] = sum / static_cast<double>(hi - lo + 1);
    }
    out[k] = estimate(column);
  }
  return out;
}

// The per-run mean of series[i][from, to) (clipped), as an estimate over runs.
Estimate mean_over(const std::vector<std::vector<double>>& series, std::size_t from,
                   std::size_t to) {
  std::vector<double> means;
  for (const std::vector<double>& s : series) {
    const std::size_t hi = std::min(to, s.size());
    if (from >= hi) continue;
    means.push_back(std::accumulate(s.begin() + static_cast<std::ptrdiff_t>(from),
                                    s.begin() + static_cast<std::ptrdiff_t>(hi), 0.0) /
                    static_cast<double>(hi - from));
  }
  return estimate(means);
}

// One number per episode per run.
template <typename F>
std::vector<std::vector<double>> per_episode(const std::vector<const RunResult*>& runs, F&& value) {
  std::vector<std::vector<double>> out;
  out.reserve(runs.size());
  for (const RunResult* run : runs) {
    std::vector<double> s;
    s.reserve(run->episodes.size());
    for (const EpisodeStatistics& e : run->episodes) s.push_back(value(e));
    out.push_back(std::move(s));
  }
  return out;
}

// The evaluated episodes (1-based) and, per run, the values there. Every run has the same
// schedule; a run that disagrees is an error in the runner.
struct Evaluated {
  std::vector<std::size_t> episodes;
  std::vector<std::vector<double>> values;
};

Evaluated evaluated(const std::vector<const RunResult*>& runs, double EpisodeStatistics::*field) {
  Evaluated out;
  for (const RunResult* run : runs) {
    std::vector<std::size_t> episodes;
    std::vector<double> values;
    for (const EpisodeStatistics& e : run->episodes)
      if (!std::isnan(e.*field)) {
        episodes.push_back(e.episode + 1);
        values.push_back(e.*field);
      }
    if (out.values.empty())
      out.episodes = episodes;
    else if (episodes != out.episodes)
      throw std::logic_error("runs were evaluated after different episodes");
    out.values.push_back(std::move(values));
  }
  return out;
}

std::vector<std::vector<double>> cumulative(std::vector<std::vector<double>> series) {
  for (std::vector<double>& s : series) std::partial_sum(s.begin(), s.end(), s.begin());
  return series;
}

// The first point (1-based episode) from which the mean curve stays at or above `fraction` of its
// final value: how fast a learner settles, independent of where it settles.
std::optional<std::size_t> settling_episode(const std::vector<std::size_t>& episodes,
                                            const std::vector<Estimate>& c, double fraction) {
  if (c.empty()) return std::nullopt;
  const double target = fraction * c.back().mean;
  std::optional<std::size_t> first;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c[k].mean >= target) {
      if (!first) first = episodes[k];
    } else {
      first.reset();
    }
  }
  return first;
}

// ---------------------------------------------------------------------------------------------
// Output helpers.

// Shortest round-trip form, so that equal numbers give equal bytes; NaN as an empty field.
std::string num(double v) {
  if (std::isnan(v)) return {};
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (error != std::errc()) throw std::runtime_error("number formatting failed");
  return std::string(buffer, end);
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string pm(const Estimate& e, int digits) {
  return fixed(e.mean, digits) + " ± " + fixed(e.ci95, digits);
}

nlohmann::json estimate_json(const Estimate& e) {
  auto finite = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  return {{"n", e.n}, {"mean", finite(e.mean)}, {"sd", finite(e.sd)}, {"ci95", finite(e.ci95)}};
}

// The tidy curve files: one row per agent x quantity x window x episode.
constexpr const char* curve_header = "agent,quantity,window,episode,n,mean,ci95";

struct CurveRows {
  std::ostringstream text;
  CurveRows() { text << curve_header << '\n'; }
  void add(const std::string& agent, const std::string& quantity, std::size_t window,
           const std::vector<std::size_t>& episodes, const std::vector<Estimate>& c) {
    for (std::size_t k = 0; k < c.size(); ++k)
      text << agent << ',' << quantity << ',' << window << ',' << episodes[k] << ',' << c[k].n
           << ',' << num(c[k].mean) << ',' << num(c[k].ci95) << '\n';
  }
};

void write_text(const fs::path& file, const std::string& text) {
  rmdp::write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

std::vector<std::size_t> one_based(std::size_t episodes) {
  std::vector<std::size_t> out(episodes);
  std::iota(out.begin(), out.end(), std::size_t{1});
  return out;
}

// ---------------------------------------------------------------------------------------------
// Running the experiments.

ExperimentSettings base_settings(const Options& o, const Task& task, std::size_t t) {
  ExperimentSettings s;
  // The paper's parameters (Section 5.2): epsilon 0.2, mu 0.05, lambda 0.9 are the defaults of
  // SarsaLambdaParameters; gamma is the task's (0.95), so that V^pi and the returns agree with it.
  s.parameters.sarsa.discount = task.compiled.model.discount();
  s.parameters.temperature_step = 0.05;
  s.episodes = o.episodes;
  s.max_steps = o.max_steps;
  s.runs = o.runs;
  s.jobs = o.jobs;
  // Common random numbers: run r of every agent on task t starts from the same seed, so agents
  // are compared on the same initial states where their choices agree. This also makes the
  // Sarsa(lambda) runs and the concrete level of the Abs-passive runs the same learner, which
  // the program checks (Algorithm 3 only observes).
  s.seed = rmdp::derive_seed(o.seed, t);
  return s;
}

// The master seed of S2L-RL with reuse on task t (one experiment per run, as its past policies
// differ per run; run r is that experiment's first_run, so it is seeded derive_seed(this, r), as
// run r of a study part with seed stream 1000 is). Stream 1000 + t keeps these apart from the
// per-task seeds above.
std::uint64_t reuse_seed(const Options& o, std::size_t t) {
  return rmdp::derive_seed(o.seed, 1000 + t);
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Progress on stderr (stdout carries the report).
__attribute__((format(printf, 1, 2))) void note(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::fputs("[navigation] ", stderr);
  std::vfprintf(stderr, format, args);
  std::fputc('\n', stderr);
  va_end(args);
}

bool same_concrete_learner(const ExperimentResult& a, const ExperimentResult& b) {
  if (a.runs.size() != b.runs.size()) return false;
  for (std::size_t r = 0; r < a.runs.size(); ++r) {
    const auto& x = a.runs[r].episodes;
    const auto& y = b.runs[r].episodes;
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k].steps != y[k].steps || x[k].discounted_return != y[k].discounted_return)
        return false;
    if (a.runs[r].concrete_q.num_entries() != b.runs[r].concrete_q.num_entries() ||
        !std::equal(a.runs[r].concrete_q.data(),
                    a.runs[r].concrete_q.data() + a.runs[r].concrete_q.num_entries(),
                    b.runs[r].concrete_q.data()))
      return false;
  }
  return true;
}

Results run_all(const Options& o, const std::vector<std::unique_ptr<Task>>& tasks,
                const fs::path& out_dir) {
  Results res;
  const std::size_t n = tasks.size();
  for (auto& v : res.by_task) v.resize(n);

  // Sarsa(lambda), Abs-active, Abs-passive, S2L-RL without reuse: R runs per task on J threads.
  for (Agent a : {sarsa, active, passive, s2l}) {
    const Clock::time_point start = Clock::now();
    for (std::size_t t = 0; t < n; ++t) {
      ExperimentSettings s = base_settings(o, *tasks[t], t);
      s.algorithm = a == sarsa     ? rmdp::experiment::Algorithm::sarsa
                    : a == active  ? rmdp::experiment::Algorithm::active
                    : a == passive ? rmdp::experiment::Algorithm::passive
                                   : rmdp::experiment::Algorithm::s2l;
      // Figure 1 needs V^pi of Abs-active and Abs-passive; the Concrete curve is the concrete
      // level of the Abs-passive runs (the same learner as the Sarsa(lambda) runs, checked below),
      // so Sarsa(lambda) and S2L-RL are not evaluated: that halves the evaluation time.
      s.eval_every = (a == active || a == passive) ? o.eval_every : 0;
      s.parameters.initial_temperature = tau0_without_reuse;
      res.by_task[a][t] = rmdp::experiment::run_experiment(tasks[t]->abstraction, s);
      if (a == passive) res.optimal_value.push_back(res.by_task[a][t].optimal_value.value_or(nan));
    }
    res.seconds[a] = seconds_since(start);
    note("%-12s %zu tasks x %zu runs x %zu episodes: %.2f s", agent_id[a], n, o.runs, o.episodes,
         res.seconds[a]);
  }
  res.sarsa_equals_passive_concrete = true;
  for (std::size_t t = 0; t < n; ++t)
    res.sarsa_equals_passive_concrete &=
        same_concrete_learner(res.by_task[sarsa][t], res.by_task[passive][t]);
  // Figure 1's Concrete curve is the evaluated concrete level of the Abs-passive runs; it stands
  // for Sarsa(lambda) only while S2lRl following pi_c reproduces SarsaLambda::run_episode bit for
  // bit (s2l_rl.hpp promises it). If that ever breaks, say so instead of plotting the wrong curve.
  if (!res.sarsa_equals_passive_concrete)
    throw std::runtime_error(
        "the Sarsa(lambda) runs and the concrete level of the Abs-passive runs differ although "
        "they have the same "
        "seeds (S2lRl following pi_c no longer reproduces SarsaLambda::run_episode): Figure 1's "
        "Concrete curve "
        "would not be Sarsa(lambda)'s; evaluate the Sarsa(lambda) runs instead");

  // S2L-RL with reuse, leave-one-out: for task t, run r, the past policies are the final Q_ab of
  // run r of S2L-RL without reuse on every other task, as policy records bound to task t.
  const Clock::time_point start = Clock::now();
  std::vector<std::vector<rmdp::transfer::AbstractPolicyRecord>> records(n);
  for (std::size_t u = 0; u < n; ++u)
    for (const RunResult& run : res.by_task[s2l][u].runs)
      records[u].push_back(rmdp::transfer::make_policy_record(tasks[u]->abstraction, run.abstract_q,
                                                              tasks[u]->compiled.domain_name,
                                                              tasks[u]->compiled.parameters));
  // Run 0's policies also go to files, through the same save/load path `rmdp learn` users take.
  fs::create_directories(out_dir / "policies");
  for (std::size_t u = 0; u < n; ++u) {
    const fs::path file = out_dir / "policies" / ("goal" + tasks[u]->goal + ".run0.policy.json");
    rmdp::transfer::save_policy_file(records[u][0], file);
    res.policy_files.push_back(file.string());
  }

  std::vector<RunResult> reuse_runs(n * o.runs);
  std::vector<std::vector<rmdp::transfer::BindStatistics>> bind_stats(n * o.runs);
  std::vector<std::vector<double>> past_values(n * o.runs);
  std::vector<double> own_values(n * o.runs);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      for (std::size_t i; !failed.load() && (i = next.fetch_add(1)) < reuse_runs.size();) {
        const std::size_t t = i / o.runs, r = i % o.runs;
        const Task& target = *tasks[t];
        std::vector<rmdp::agents::PastPolicy> bound;
        for (std::size_t u = 0; u < n; ++u) {
          if (u == t) continue;
          // Run 0 is read back from its file, the others are bound from the records in memory.
          rmdp::transfer::BoundPastPolicy b =
              r == 0 ? rmdp::transfer::load_past_policy(res.policy_files[u], target.abstraction,
                                                        target.compiled.domain_name)
                     : rmdp::transfer::bind_past_policy(
                           records[u][r], target.abstraction, target.compiled.domain_name,
                           "goal" + tasks[u]->goal + ".run" + std::to_string(r));
          bind_stats[i].push_back(b.statistics);
          bound.push_back(std::move(b.policy));
        }
        // The exact value of each transferred policy followed greedily on its target.
        for (const rmdp::agents::PastPolicy& p : bound)
          past_values[i].push_back(rmdp::agents::policy_value(
              target.compiled.model,
              rmdp::agents::past_policy_distribution(target.abstraction, p)));
        own_values[i] = rmdp::agents::policy_value(
            target.compiled.model, rmdp::agents::grounded_abstract_distribution(
                                       target.abstraction, res.by_task[s2l][t].runs[r].abstract_q));
        ExperimentSettings s = base_settings(o, target, t);
        s.algorithm = rmdp::experiment::Algorithm::s2l;
        s.parameters.initial_temperature = tau0_with_reuse;
        s.runs = 1;
        s.jobs = 1;
        s.seed = reuse_seed(o, t);
        s.first_run = r;
        s.eval_every = 0;
        ExperimentResult one = rmdp::experiment::run_experiment(target.abstraction, s, bound);
        reuse_runs[i] = std::move(one.runs.front());
        reuse_runs[i].run = r;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed.store(true);
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t j = 0; j < std::min(o.jobs, reuse_runs.size()); ++j) pool.emplace_back(worker);
  }
  if (failure) std::rethrow_exception(failure);
  for (std::size_t t = 0; t < n; ++t)
    for (std::size_t r = 0; r < o.runs; ++r)
      res.by_task[reuse][t].runs.push_back(std::move(reuse_runs[t * o.runs + r]));
  for (std::size_t t = 0; t < n; ++t) {
    std::size_t k = 0;
    for (std::size_t u = 0; u < n; ++u) {
      if (u == t) continue;
      BindSummary b;
      b.source = u;
      b.target = t;
      b.target_states = tasks[t]->abstraction.num_abstract_states();
      for (std::size_t r = 0; r < o.runs; ++r) {
        const rmdp::transfer::BindStatistics& st = bind_stats[t * o.runs + r][k];
        b.value += past_values[t * o.runs + r][k];
        b.matched_states += static_cast<double>(st.matched_states);
        b.known_states += static_cast<double>(st.known_states);
        b.dropped_actions += static_cast<double>(st.dropped_actions);
      }
      b.matched_states /= static_cast<double>(o.runs);
      b.known_states /= static_cast<double>(o.runs);
      b.dropped_actions /= static_cast<double>(o.runs);
      b.value /= static_cast<double>(o.runs);
      res.binds.push_back(b);
      ++k;
    }
  }
  for (std::size_t t = 0; t < n; ++t) {
    TargetSummary ts;
    for (std::size_t r = 0; r < o.runs; ++r)
      ts.own_abstract_value += own_values[t * o.runs + r] / static_cast<double>(o.runs);
    res.targets.push_back(ts);
  }
  res.seconds[reuse] = seconds_since(start);
  note("%-12s %zu tasks x %zu runs x %zu episodes: %.2f s (policy records and binding included)",
       agent_id[reuse], n, o.runs, o.episodes, res.seconds[reuse]);
  return res;
}

// ---------------------------------------------------------------------------------------------
// Analysis: the curves, the numbers, the paper's claims.

struct Claim {
  std::string id;
  std::string paper;  // what the paper says
  bool holds = false;
  std::string evidence;
};

struct Analysis {
  CurveRows figure1, figure3, figure4;
  nlohmann::json summary;
  std::vector<Claim> claims;
  std::string report;
};

bool above(const Estimate& a, const Estimate& b) {
  return a.mean - a.ci95 > b.mean + b.ci95;
}

Analysis analyse(const Options& o, const std::vector<std::unique_ptr<Task>>& tasks,
                 const Results& res) {
  Analysis an;
  std::ostringstream rep;
  const std::size_t K = o.episodes;
  const std::vector<std::size_t> episodes = one_based(K);
  const std::size_t early = std::min(early_episodes, K);

  // ---- Figure 1: V^pi of the greedy policies.
  const std::vector<const RunResult*> passive_runs = res.runs(passive);
  struct ValueCurve {
    std::string agent;
    Evaluated data;
    std::vector<Estimate> c;
  };
  std::vector<ValueCurve> values;
  values.push_back({"concrete", evaluated(passive_runs, &EpisodeStatistics::concrete_value), {}});
  values.push_back(
      {"abs_active", evaluated(res.runs(active), &EpisodeStatistics::abstract_value), {}});
  values.push_back(
      {"abs_passive", evaluated(passive_runs, &EpisodeStatistics::abstract_value), {}});
  double v_star = 0.0;
  for (double v : res.optimal_value) v_star += v / static_cast<double>(res.optimal_value.size());
  for (ValueCurve& v : values) {
    v.c = curve(v.data.values, 1);
    an.figure1.add(v.agent, "policy_value", 1, v.data.episodes, v.c);
  }
  {
    // V* is exact per task; its row is the average over tasks (ci95 0: nothing is estimated).
    std::vector<Estimate> flat(values.front().data.episodes.size());
    for (Estimate& e : flat) e = {tasks.size(), v_star, 0.0, 0.0};
    an.figure1.add("optimal", "policy_value", 1, values.front().data.episodes, flat);
  }
  // Per-run means over the evaluated episodes within the first `early` episodes and over all.
  auto value_mean = [&](const ValueCurve& v, std::size_t upto) {
    std::size_t points = 0;
    while (points < v.data.episodes.size() && v.data.episodes[points] <= upto) ++points;
    return mean_over(v.data.values, 0, points);
  };
  auto final_value = [&](const ValueCurve& v) {
    return mean_over(v.data.values, v.data.episodes.size() - 1, v.data.episodes.size());
  };

  // ---- Figure 3: discounted return per episode and its running sum.
  struct ReturnCurve {
    Agent agent;
    std::vector<std::vector<double>> per_run;
  };
  std::vector<ReturnCurve> returns;
  for (Agent a : {sarsa, s2l, reuse})
    returns.push_back({a, per_episode(res.runs(a), [](const EpisodeStatistics& e) {
                         return e.discounted_return;
                       })});
  for (const ReturnCurve& r : returns) {
    an.figure3.add(agent_id[r.agent], "discounted_return", 1, episodes, curve(r.per_run, 1));
    if (o.window > 1)
      an.figure3.add(agent_id[r.agent], "discounted_return", o.window, episodes,
                     curve(r.per_run, o.window));
    an.figure3.add(agent_id[r.agent], "cumulative_discounted_return", 1, episodes,
                   curve(cumulative(r.per_run), 1));
  }

  // ---- Figure 4: policy usage of S2L-RL (with and without reuse).
  constexpr std::array<PolicyKind, 3> kinds{PolicyKind::concrete, PolicyKind::abstract,
                                            PolicyKind::past};
  struct Usage {
    Agent agent;
    std::array<std::vector<std::vector<double>>, 3> per_run;
  };
  std::vector<Usage> usage;
  for (Agent a : {reuse, s2l}) {
    Usage u{a, {}};
    for (std::size_t k = 0; k < kinds.size(); ++k)
      u.per_run[k] = per_episode(res.runs(a), [&](const EpisodeStatistics& e) {
        return e.policy == kinds[k] ? 1.0 : 0.0;
      });
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      an.figure4.add(agent_id[a], rmdp::agents::to_string(kinds[k]), 1, episodes,
                     curve(u.per_run[k], 1));
      if (o.window > 1)
        an.figure4.add(agent_id[a], rmdp::agents::to_string(kinds[k]), o.window, episodes,
                       curve(u.per_run[k], o.window));
    }
    usage.push_back(std::move(u));
  }

  // ---- The report and summary.json.
  nlohmann::json& js = an.summary;
  js["command"] = o.command_line;
  js["settings"] = {{"runs_per_task", o.runs},
                    {"episodes", K},
                    {"max_steps", o.max_steps},
                    {"seed", o.seed},
                    {"jobs", o.jobs},
                    {"eval_every", o.eval_every},
                    {"window", o.window},
                    {"early_episodes", early},
                    {"epsilon", 0.2},
                    {"learning_rate", 0.05},
                    {"discount", tasks.front()->compiled.model.discount()},
                    {"lambda", 0.9},
                    {"delta_tau", 0.05},
                    {"tau0_without_reuse", tau0_without_reuse},
                    {"tau0_with_reuse", tau0_with_reuse}};
  const rmdp::abstraction::AbstractionSettings abs = reproduction_abstraction(o.explore_by);
  js["abstraction"] = {
      {"abstracted_types",
       abs.abstracted_types ? nlohmann::json(*abs.abstracted_types) : nlohmann::json("all")},
      {"left_out_predicates", abs.left_out_predicates},
      {"semantics", rmdp::abstraction::to_string(abs.semantics)},
      {"explore_by", abs.explore_by}};

  rep << "Reproduction of Figures 1, 3, 4 on domains/navigation.rmdp\n";
  rep << "command: " << o.command_line << "\n";
  rep << "settings: " << tasks.size() << " tasks x " << o.runs
      << " runs = " << tasks.size() * o.runs << " runs per agent, " << K << " episodes of at most "
      << o.max_steps << " steps, seed " << o.seed << ", V^pi after episode 1 and every "
      << o.eval_every << " episodes, smoothing window " << o.window << "\n";
  rep << "parameters: epsilon 0.2, mu 0.05, gamma " << tasks.front()->compiled.model.discount()
      << ", lambda 0.9, delta_tau 0.05, tau0 " << tau0_without_reuse << " (no reuse) / "
      << tau0_with_reuse << " (reuse); trace cut-off 1e-4, Q_0 = 0\n";
  rep << "abstraction: abstracted types "
      << (abs.abstracted_types ? std::to_string(abs.abstracted_types->size()) + " listed"
                               : std::string("all"))
      << ", left-out predicates " << abs.left_out_predicates.size() << ", semantics "
      << rmdp::abstraction::to_string(abs.semantics) << "\n\n";

  rep << "Tasks (V* by value iteration; b0 uniform over the non-goal cells)\n";
  rep << "  goal  |S|  |S_ab|  |A_ab|  mean alphas/sigma        V*\n";
  js["tasks"] = nlohmann::json::array();
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const rmdp::abstraction::Abstraction& a = tasks[t]->abstraction;
    char line[160];
    std::snprintf(line, sizeof line, "  %4s  %3zu  %6zu  %6zu  %17.2f  %8.5f\n",
                  tasks[t]->goal.c_str(), a.num_states(), a.num_abstract_states(),
                  a.num_abstract_actions(), a.mean_abstract_actions(), res.optimal_value[t]);
    rep << line;
    js["tasks"].push_back({{"goal", tasks[t]->goal},
                           {"states", a.num_states()},
                           {"abstract_states", a.num_abstract_states()},
                           {"abstract_actions", a.num_abstract_actions()},
                           {"mean_abstract_actions_per_state", a.mean_abstract_actions()},
                           {"optimal_value", res.optimal_value[t]}});
  }
  rep << "  average V* = " << fixed(v_star, 5) << "\n\n";
  js["optimal_value_average"] = v_star;

  rep << "Figure 1: V^pi of the greedy policy (mean ± 95% CI over runs)\n";
  rep << "  agent          after ep. 1        mean ep. 1-" << early
      << "     mean all          final        final/V*  settles(90%)\n";
  js["figure1"] = nlohmann::json::object();
  std::array<Estimate, 3> v_early, v_all, v_final;
  std::array<std::optional<std::size_t>, 3> settles;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const ValueCurve& v = values[i];
    v_early[i] = value_mean(v, early);
    v_all[i] = value_mean(v, K);
    v_final[i] = final_value(v);
    settles[i] = settling_episode(v.data.episodes, v.c, 0.9);
    char line[240];
    std::snprintf(line, sizeof line, "  %-12s %-17s %-17s %-17s %-17s %6.3f  %s\n", v.agent.c_str(),
                  pm(v.c.front(), 4).c_str(), pm(v_early[i], 4).c_str(), pm(v_all[i], 4).c_str(),
                  pm(v_final[i], 4).c_str(), v_final[i].mean / v_star,
                  settles[i] ? std::to_string(*settles[i]).c_str() : "never");
    rep << line;
    js["figure1"][v.agent] = {
        {"first", estimate_json(v.c.front())},
        {"mean_first_episodes", estimate_json(v_early[i])},
        {"mean_all_episodes", estimate_json(v_all[i])},
        {"final", estimate_json(v_final[i])},
        {"final_over_optimal", v_final[i].mean / v_star},
        {"settling_episode_90", settles[i] ? nlohmann::json(*settles[i]) : nlohmann::json()}};
  }
  rep << "  (settles: first evaluated episode from which the mean curve stays >= 90% of its final "
         "value)\n";
  rep << "  Concrete = the concrete level of the Abs-passive runs; identical to the Sarsa(lambda) "
         "runs: "
      << (res.sarsa_equals_passive_concrete
              ? "yes (every episode's steps and return, and the final Q, bit for bit)"
              : "NO")
      << "\n\n";
  js["sarsa_equals_passive_concrete"] = res.sarsa_equals_passive_concrete;

  rep << "Figure 3: discounted return per episode (mean ± 95% CI over runs of the per-run means)\n";
  const std::size_t very_early = std::min(very_early_episodes, K);
  rep << "  agent              ep. 1-" << very_early << "           ep. 1-" << early
      << "          ep. 1-" << K << "         last 100         cumulative at " << K << "\n";
  js["figure3"] = nlohmann::json::object();
  std::array<Estimate, 3> g_very_early, g_early, g_all, g_cum;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const ReturnCurve& r = returns[i];
    g_very_early[i] = mean_over(r.per_run, 0, very_early);
    g_early[i] = mean_over(r.per_run, 0, early);
    g_all[i] = mean_over(r.per_run, 0, K);
    const Estimate last = mean_over(r.per_run, K > 100 ? K - 100 : 0, K);
    const std::vector<std::vector<double>> cum = cumulative(r.per_run);
    g_cum[i] = mean_over(cum, K - 1, K);
    char line[240];
    std::snprintf(line, sizeof line, "  %-18s %-17s %-17s %-17s %-17s %s\n", agent_id[r.agent],
                  pm(g_very_early[i], 4).c_str(), pm(g_early[i], 4).c_str(),
                  pm(g_all[i], 4).c_str(), pm(last, 4).c_str(), pm(g_cum[i], 2).c_str());
    rep << line;
    js["figure3"][agent_id[r.agent]] = {
        {"mean_very_first_episodes", estimate_json(g_very_early[i])},
        {"mean_first_episodes", estimate_json(g_early[i])},
        {"mean_all_episodes", estimate_json(g_all[i])},
        {"mean_last_100", estimate_json(last)},
        {"cumulative_final", estimate_json(g_cum[i])}};
  }
  rep << "\n";

  rep << "Figure 4: policy usage (share of all episodes of all runs)\n";
  rep << "  agent        policy     all episodes   ep. 1-" << usage_split << "   ep. "
      << usage_split + 1 << "-" << K << "\n";
  js["figure4"] = nlohmann::json::object();
  std::array<std::array<double, 3>, 2> share_all{}, share_early{}, share_late{};
  for (std::size_t i = 0; i < usage.size(); ++i) {
    const Usage& u = usage[i];
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      share_all[i][k] = mean_over(u.per_run[k], 0, K).mean;
      share_early[i][k] = mean_over(u.per_run[k], 0, std::min(usage_split, K)).mean;
      share_late[i][k] = K > usage_split ? mean_over(u.per_run[k], usage_split, K).mean : nan;
      char line[200];
      std::snprintf(line, sizeof line, "  %-12s %-9s  %11.1f%%  %10.1f%%  %10s%%\n",
                    agent_id[u.agent], rmdp::agents::to_string(kinds[k]), 100.0 * share_all[i][k],
                    100.0 * share_early[i][k], fixed(100.0 * share_late[i][k], 1).c_str());
      rep << line;
      js["figure4"][agent_id[u.agent]][rmdp::agents::to_string(kinds[k])] = {
          {"all", share_all[i][k]},
          {"first_episodes", share_early[i][k]},
          {"later_episodes",
           std::isnan(share_late[i][k]) ? nlohmann::json() : nlohmann::json(share_late[i][k])}};
    }
  }
  rep << "  (paper, S2L-RL with reuse over 1000 episodes: concrete 86%, abstract 4%, past 10%)\n\n";

  rep << "Leave-one-out transfer: how the past policies matched each target task, and V^pi of each "
         "followed\n"
         "greedily on the target (mean over runs); own = the target's own S2L-RL abstract policy "
         "at the end\n";
  rep << "  target  source  target sigmas  file entries matched  sigmas with advice  V^pi(past)  "
         "V^pi(own)      V*\n";
  js["transfer"] = nlohmann::json::array();
  for (const BindSummary& b : res.binds) {
    char line[200];
    std::snprintf(line, sizeof line, "  %6s  %6s  %13zu  %20.1f  %18.1f  %10.4f  %9.4f  %6.4f\n",
                  tasks[b.target]->goal.c_str(), tasks[b.source]->goal.c_str(), b.target_states,
                  b.matched_states, b.known_states, b.value,
                  res.targets[b.target].own_abstract_value, res.optimal_value[b.target]);
    rep << line;
    js["transfer"].push_back(
        {{"target", tasks[b.target]->goal},
         {"source", tasks[b.source]->goal},
         {"target_abstract_states", b.target_states},
         {"matched_states", b.matched_states},
         {"known_states", b.known_states},
         {"dropped_actions", b.dropped_actions},
         {"past_policy_value", b.value},
         {"own_abstract_policy_value", res.targets[b.target].own_abstract_value},
         {"optimal_value", res.optimal_value[b.target]}});
  }
  rep << "\n";

  // ---- The paper's claims, each decided on our numbers (CI = 95% confidence half-width).
  enum { C = 0, A = 1, P = 2 };     // values[]: concrete, abs_active, abs_passive
  enum { SA = 0, S2 = 1, RE = 2 };  // returns[]: sarsa, s2l, s2l_reuse
  auto settles_before = [&](std::size_t a, std::size_t b) {
    return settles[a] && (!settles[b] || *settles[a] < *settles[b]);
  };
  auto ep = [&](std::size_t i) {
    return settles[i] ? std::to_string(*settles[i]) : std::string("never");
  };
  an.claims.push_back({"abstract-faster",
                       "both abstract learners converge faster than the concrete one (Fig. 1)",
                       settles_before(A, C) && settles_before(P, C),
                       "episode from which V^pi stays >= 90% of its final value: concrete " +
                           ep(C) + ", active " + ep(A) + ", passive " + ep(P)});
  an.claims.push_back({"abstract-better-early",
                       "both abstract learners perform better than the concrete one in the initial "
                       "episodes (Fig. 1)",
                       above(v_early[A], v_early[C]) && above(v_early[P], v_early[C]),
                       "mean V^pi over episodes 1-" + std::to_string(early) + ": concrete " +
                           pm(v_early[C], 4) + ", active " + pm(v_early[A], 4) + ", passive " +
                           pm(v_early[P], 4)});
  an.claims.push_back(
      {"passive-beats-active", "active abstraction is significantly worse than passive (Fig. 1)",
       above(v_all[P], v_all[A]) && above(v_final[P], v_final[A]),
       "mean V^pi over all episodes: passive " + pm(v_all[P], 4) + ", active " + pm(v_all[A], 4) +
           "; final: passive " + pm(v_final[P], 4) + ", active " + pm(v_final[A], 4)});
  an.claims.push_back(
      {"abstract-below-optimum",
       "neither abstract learner reaches the optimal concrete policy (Fig. 1)",
       v_final[A].mean + v_final[A].ci95 < v_star && v_final[P].mean + v_final[P].ci95 < v_star,
       "final V^pi: active " + pm(v_final[A], 4) + ", passive " + pm(v_final[P], 4) +
           "; average V* " + fixed(v_star, 4) + "; concrete " + pm(v_final[C], 4)});
  an.claims.push_back({"s2l-above-sarsa-early",
                       "S2L-RL improves over Sarsa(λ) in the initial episodes (Fig. 3)",
                       above(g_early[S2], g_early[SA]),
                       "mean discounted return over episodes 1-" + std::to_string(early) +
                           ": S2L-RL " + pm(g_early[S2], 4) + ", Sarsa(λ) " + pm(g_early[SA], 4)});
  an.claims.push_back({"s2l-accumulates-more",
                       "S2L-RL accumulates more reward during the whole learning (Sec. 5.2)",
                       above(g_cum[S2], g_cum[SA]),
                       "cumulative discounted return after " + std::to_string(K) +
                           " episodes: S2L-RL " + pm(g_cum[S2], 2) + ", Sarsa(λ) " +
                           pm(g_cum[SA], 2)});
  an.claims.push_back({"reuse-above-sarsa-early",
                       "S2L-RL with reuse is above Sarsa(λ) in the initial episodes (Fig. 3)",
                       above(g_early[RE], g_early[SA]),
                       "mean discounted return over episodes 1-" + std::to_string(early) +
                           ": with reuse " + pm(g_early[RE], 4) + ", Sarsa(λ) " +
                           pm(g_early[SA], 4)});
  an.claims.push_back(
      {"reuse-above-s2l-early",
       "with reuse the performance is even better: past policies guide the agent in the very "
       "beginning (Fig. 3)",
       above(g_very_early[RE], g_very_early[S2]),
       "mean discounted return with / without reuse: episodes 1-" + std::to_string(very_early) +
           " " + pm(g_very_early[RE], 4) + " / " + pm(g_very_early[S2], 4) + "; episodes 1-" +
           std::to_string(early) + " " + pm(g_early[RE], 4) + " / " + pm(g_early[S2], 4) +
           "; all episodes " + pm(g_all[RE], 4) + " / " + pm(g_all[S2], 4)});
  {
    // "The contribution of past and abstract policies is concentrated in the first 200 episodes
    // and thereafter the concrete policy assumes the actions": read as more than half of the
    // non-concrete episodes fall in the first 200, and >= 90% of the later ones follow pi_c.
    const double late_concrete = share_late[0][0];
    const double other_all = 1.0 - share_all[0][0];
    const double other_early = 1.0 - share_early[0][0];
    const double fraction_early =
        other_all > 0.0 ? other_early * static_cast<double>(std::min(usage_split, K)) /
                              (other_all * static_cast<double>(K))
                        : 1.0;
    an.claims.push_back({"concrete-dominates-late",
                         "past and abstract policies are used mostly in the first 200 episodes, "
                         "then the concrete one "
                         "(Fig. 4)",
                         !std::isnan(late_concrete) && late_concrete >= 0.9 && fraction_early > 0.5,
                         "S2L-RL with reuse: concrete share after episode " +
                             std::to_string(usage_split) + " " + fixed(100.0 * late_concrete, 1) +
                             "%; share of the abstract+past episodes that fall in "
                             "episodes 1-" +
                             std::to_string(usage_split) + ": " + fixed(100.0 * fraction_early, 1) +
                             "%"});
  }
  rep << "Behaviour (mean over all episodes of all runs)\n";
  rep << "  agent        steps/episode  goal reached  grounding fallbacks/step  final W_j (S2L-RL: "
         "concrete, abstract, past...)\n";
  std::array<std::array<double, 3>, num_agents>
      dominant{};  // runs whose last 100 episodes mostly follow a kind
  js["behaviour"] = nlohmann::json::object();
  for (std::size_t a = 0; a < num_agents; ++a) {
    double steps = 0.0, goals = 0.0, fallbacks = 0.0, episodes_n = 0.0;
    std::vector<double> w, w_runs;
    std::size_t runs_n = 0;
    for (const RunResult* run : res.runs(static_cast<Agent>(a))) {
      std::array<std::size_t, 3> late{};
      for (std::size_t k = run->episodes.size() > 100 ? run->episodes.size() - 100 : 0;
           k < run->episodes.size(); ++k)
        ++late[static_cast<std::size_t>(run->episodes[k].policy)];
      const std::size_t late_n = std::min<std::size_t>(100, run->episodes.size());
      for (std::size_t k = 0; k < 3; ++k) dominant[a][k] += 2 * late[k] > late_n ? 1.0 : 0.0;
      for (const EpisodeStatistics& e : run->episodes) {
        steps += static_cast<double>(e.steps);
        goals += e.goal_reached ? 1.0 : 0.0;
        fallbacks += static_cast<double>(e.grounding_fallbacks);
        episodes_n += 1.0;
      }
      // W_j is 0 until j is first followed; average it over the runs that followed j.
      if (w.size() < run->policy_values.size())
        w.resize(run->policy_values.size(), 0.0), w_runs.resize(w.size(), 0.0);
      for (std::size_t j = 0; j < run->policy_values.size(); ++j)
        if (run->policy_counts[j] > 0) w[j] += run->policy_values[j], w_runs[j] += 1.0;
      ++runs_n;
    }
    for (std::size_t k = 0; k < 3; ++k) dominant[a][k] /= static_cast<double>(runs_n);
    std::string ws;
    for (std::size_t j = 0; j < w.size(); ++j) {
      w[j] = w_runs[j] > 0.0 ? w[j] / w_runs[j] : nan;
      ws += (ws.empty() ? "" : ", ") + fixed(w[j], 4);
    }
    char line[240];
    std::snprintf(line, sizeof line, "  %-12s %13.1f  %11.1f%%  %24.3f  %s\n", agent_id[a],
                  steps / episodes_n, 100.0 * goals / episodes_n, fallbacks / std::max(1.0, steps),
                  ws.empty() ? "-" : ws.c_str());
    rep << line;
    js["behaviour"][agent_id[a]] = {
        {"steps_per_episode", steps / episodes_n},
        {"goal_reached", goals / episodes_n},
        {"grounding_fallbacks_per_step", fallbacks / std::max(1.0, steps)},
        {"final_policy_values", w}};
  }
  rep << "  (W_j: the mean discounted return of the episodes that followed policy j, Algorithm 4, "
         "averaged over\n"
         "  the runs that followed j at least once)\n";
  for (Agent a : {s2l, reuse}) {
    rep << "  " << agent_id[a] << ": runs whose last 100 episodes mostly (> 50%) follow concrete "
        << fixed(100.0 * dominant[a][0], 1) << "%, abstract " << fixed(100.0 * dominant[a][1], 1)
        << "%, past " << fixed(100.0 * dominant[a][2], 1) << "%\n";
    js["behaviour"][agent_id[a]]["runs_dominated_at_end"] = {
        {"concrete", dominant[a][0]}, {"abstract", dominant[a][1]}, {"past", dominant[a][2]}};
  }
  rep << "\n";

  rep << "The paper's claims on our runs (a difference counts only when the 95% CIs do not "
         "overlap)\n";
  js["claims"] = nlohmann::json::array();
  for (const Claim& c : an.claims) {
    rep << "  [" << (c.holds ? "holds" : "FAILS") << "] " << c.id << ": " << c.paper
        << "\n          " << c.evidence << "\n";
    js["claims"].push_back(
        {{"id", c.id}, {"paper", c.paper}, {"holds", c.holds}, {"evidence", c.evidence}});
  }
  rep << "\n";

  rep << "Wall time: compile " << fixed(res.compile_seconds, 2) << " s";
  js["seconds"] = {{"compile", res.compile_seconds}};
  for (std::size_t a = 0; a < num_agents; ++a) {
    rep << ", " << agent_id[a] << " " << fixed(res.seconds[a], 2) << " s";
    js["seconds"][agent_id[a]] = res.seconds[a];
  }
  rep << " on " << o.jobs << " thread(s)\n";
  an.report = rep.str();
  return an;
}

// ---------------------------------------------------------------------------------------------
// Figures: gnuplot, run without a shell.

// A gnuplot single-quoted string literal ('' stands for a quote inside).
std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Runs argv[0] found on PATH (stdout to /dev/null when `quiet`); returns the exit status, or
// nullopt when the program cannot be started (not installed).
std::optional<int> run_program(const std::vector<std::string>& argv, bool quiet = false) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  if (quiet) ::posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int error = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return std::nullopt;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) {
    // posix_spawnp may report a missing program only through the child's exit status 127.
    if (WEXITSTATUS(status) == 127) return std::nullopt;
    return WEXITSTATUS(status);
  }
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

class MissingGnuplot : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// figure<name>.gp draws DATA into OUTPUT in FORMAT (svg | png); each output file is written to a
// temporary name and renamed into place, so a figure is never half-written.
std::vector<std::string> draw_figures(const Options& o, const fs::path& out_dir,
                                      const std::string& subtitle) {
  if (!run_program({o.gnuplot, "--version"}, true))
    throw MissingGnuplot("gnuplot (\"" + o.gnuplot +
                         "\") cannot be run; install it (Debian: apt-get install gnuplot-nox, "
                         "see scripts/packages.txt) or pass --no-plots");
  struct Figure {
    const char* script;
    const char* data;
    const char* name;
  };
  const Figure figures[] = {{"figure1.gp", "figure1.csv", "figure1"},
                            {"figure3_return.gp", "figure3.csv", "figure3_return"},
                            {"figure3_cumulative.gp", "figure3.csv", "figure3_cumulative"},
                            {"figure4.gp", "figure4.csv", "figure4"}};
  std::vector<std::string> written;
  for (const Figure& f : figures) {
    for (const char* format : {"svg", "png"}) {
      const fs::path target = out_dir / (std::string(f.name) + "." + format);
      const fs::path temporary =
          out_dir / (std::string(f.name) + ".tmp-" + std::to_string(::getpid()) + "." + format);
      const std::string variables =
          "data=" + gnuplot_string((out_dir / f.data).string()) +
          "; output=" + gnuplot_string(temporary.string()) + "; format='" + format +
          "'; window=" + std::to_string(o.window) + "; subtitle=" + gnuplot_string(subtitle) +
          "; set loadpath " + gnuplot_string(o.plot_scripts);
      const std::optional<int> status =
          run_program({o.gnuplot, "-e", variables, (fs::path(o.plot_scripts) / f.script).string()});
      std::error_code ignored;
      if (!status || *status != 0) {
        fs::remove(temporary, ignored);
        throw std::runtime_error(std::string("gnuplot failed on ") + f.script + " (exit status " +
                                 (status ? std::to_string(*status) : std::string("?")) + ")");
      }
      fs::rename(temporary, target);
      written.push_back(target.string());
    }
  }
  return written;
}

// ---------------------------------------------------------------------------------------------

// The map of the first task with the greedy concrete policy learned by S2L-RL with reuse in its
// first run, as arrows: ASCII always, PNG and SVG (drawn by --gnuplot) unless --no-plots; a gnuplot
// failure throws, as the figures' do. Returns the files written.
std::vector<std::string> draw_learned_policy(const Options& o, const Task& task, const Results& res,
                                             const fs::path& out_dir) {
  const rmdp::model::TabularRmdp& model = task.compiled.model;
  const rmdp::learn::QFunction& q = res.by_task[reuse].front().runs.front().concrete_q;
  const rmdp::navigation::GroundPolicy policy =
      rmdp::navigation::ground_policy(model, rmdp::agents::greedy_distribution(model, q));
  const rmdp::navigation::GridMap map =
      rmdp::navigation::load_map(fs::path(o.domain).replace_extension(".map"));
  const std::vector<int> cells = rmdp::navigation::cells_of_states(model, map);
  const rmdp::navigation::CellArrows arrows =
      rmdp::navigation::arrows_of(map, model, cells, policy);
  const std::vector<int> goals{std::stoi(task.goal)};
  const std::string stem = "map_policy_goal" + task.goal;
  write_text(out_dir / (stem + ".txt"), "greedy concrete policy of S2L-RL with reuse, goal " +
                                            task.goal + ", run 1, after " +
                                            std::to_string(o.episodes) + " episodes\n" +
                                            rmdp::navigation::render_ascii(map, goals, &arrows));
  std::vector<std::string> written{stem + ".txt"};
  if (o.no_plots) return written;
  const std::string title = "goal " + task.goal + ": greedy policy learned by S2L-RL with reuse";
  rmdp::navigation::PictureOptions picture;
  picture.gnuplot = o.gnuplot;
  for (const auto& [format, extension] : {std::pair{rmdp::navigation::ImageFormat::png, ".png"},
                                          std::pair{rmdp::navigation::ImageFormat::svg, ".svg"}}) {
    picture.format = format;
    rmdp::navigation::write_gnuplot_image(map, goals, &arrows, out_dir / (stem + extension), title,
                                          picture);
    written.push_back(stem + extension);
  }
  return written;
}

int run(Options o) {
  const Clock::time_point start = Clock::now();
  const fs::path out_dir(o.out);
  // Before hours of learning: the outputs can be written, the domain is a file, the results fit.
  rmdp::cli::check_output_folder_flag("--out", out_dir);
  rmdp::cli::check_input_file_flag("--domain", o.domain);
  rmdp::cli::check_result_size(
      "--runs", o.runs, "--episodes", o.episodes,
      sizeof(rmdp::agents::EpisodeStatistics) * o.goals.size() * num_agents);
  fs::create_directories(out_dir);
  // summary.json is the commit record of the folder: the old one goes before any output of this
  // run replaces another, and the new one is written last, so it only stands next to its own files.
  fs::remove(out_dir / "summary.json");

  // Compile every goal (sequentially: one Prolog engine) and abstract it.
  const rmdp::domain::Domain domain = rmdp::domain::load_domain(o.domain);
  std::vector<std::unique_ptr<Task>> tasks;
  for (const std::string& goal : o.goals)
    tasks.push_back(std::make_unique<Task>(goal, rmdp::domain::compile(domain, {{"goal", goal}}),
                                           o.explore_by));
  const double compile_seconds = seconds_since(start);
  note(
      "compiled and abstracted %zu tasks in %.2f s; %zu runs x %zu episodes per task and agent, "
      "%zu threads",
      tasks.size(), compile_seconds, o.runs, o.episodes, o.jobs);

  Results res = run_all(o, tasks, out_dir);
  res.compile_seconds = compile_seconds;
  Analysis an = analyse(o, tasks, res);

  write_text(out_dir / "figure1.csv", an.figure1.text.str());
  write_text(out_dir / "figure3.csv", an.figure3.text.str());
  write_text(out_dir / "figure4.csv", an.figure4.text.str());

  // Figures of an earlier run in this folder go first: figures never disagree with the CSVs.
  for (const char* name : {"figure1", "figure3_return", "figure3_cumulative", "figure4"})
    for (const char* format : {".svg", ".png"}) fs::remove(out_dir / (std::string(name) + format));
  for (const char* format : {".svg", ".png"})
    fs::remove(out_dir / ("map_policy_goal" + tasks.front()->goal + format));
  std::vector<std::string> figures;
  std::optional<std::string> plot_error;
  if (o.no_plots)
    figures = draw_learned_policy(o, *tasks.front(), res, out_dir);  // the ASCII map only
  if (!o.no_plots) {
    const std::string subtitle = std::to_string(tasks.size()) + " tasks × " +
                                 std::to_string(o.runs) + " runs, seed " + std::to_string(o.seed);
    try {
      figures = draw_figures(o, out_dir, subtitle);
      const std::vector<std::string> policy_maps =
          draw_learned_policy(o, *tasks.front(), res, out_dir);
      figures.insert(figures.end(), policy_maps.begin(), policy_maps.end());
    } catch (const std::exception& e) {
      plot_error = e.what();
    }
  }
  res.total_seconds = seconds_since(start);
  an.summary["seconds"]["total"] = res.total_seconds;
  an.summary["figures"] = figures;
  an.summary["policy_files"] = res.policy_files;
  an.report += "Total wall time " + fixed(res.total_seconds, 2) +
               " s (compilation, learning, analysis, figures)\n";
  write_text(out_dir / "report.txt", an.report);
  // The summary last: a summary.json is only ever next to the complete outputs of its run.
  write_text(out_dir / "summary.json", an.summary.dump(2) + "\n");

  std::fputs(an.report.c_str(), stdout);
  std::printf("wrote %s/{figure1,figure3,figure4}.csv, summary.json, report.txt%s\n", o.out.c_str(),
              figures.empty() ? "" : " and the figures (SVG, PNG)");
  if (plot_error) {
    std::fprintf(stderr, "error: %s (the CSVs, report.txt and summary.json are written)\n",
                 plot_error->c_str());
    return 1;
  }
  bool failed = false;
  for (const std::string& id : o.require) {
    for (const Claim& c : an.claims)
      if (c.id == id && !c.holds) {
        std::fprintf(stderr, "error: required claim %s does not hold: %s\n", id.c_str(),
                     c.evidence.c_str());
        failed = true;
      }
  }
  return failed ? 2 : 0;
}

const std::vector<std::string> claim_ids{
    "abstract-faster",         "abstract-better-early", "passive-beats-active",
    "abstract-below-optimum",  "s2l-above-sarsa-early", "s2l-accumulates-more",
    "reuse-above-sarsa-early", "reuse-above-s2l-early", "concrete-dominates-late"};

}  // namespace

int main(int argc, char** argv) {
  // Each exact evaluation (Eigen's SparseLU, tens of thousands per run) allocates and frees
  // large work arrays. With glibc's defaults these are mmap-ed or trimmed back with madvise on
  // every free, and in a multi-threaded process each madvise is a TLB shoot-down on all cores:
  // measured on the 2-core VM of docs/performance.md, 8 s of system time out of 33 s of wall
  // time. Keeping freed memory in the process removes it (0.3 s); the peak stays tens of MB.
  ::mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  ::mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "Reproduces Figures 1, 3 and 4 of the S2L-RL paper on the robot-navigation domain "
      "(docs/reproduction.md)."};
  Options o;
  const auto count = rmdp::cli::count_in(1, 100'000'000);
  app.add_option("--runs", o.runs, "repetitions per task (the paper: 30)")
      ->capture_default_str()
      ->check(count);
  app.add_option("--episodes", o.episodes, "episodes per run, K")
      ->capture_default_str()
      ->check(count);
  app.add_option("--max-steps", o.max_steps, "steps per episode at most, H")
      ->capture_default_str()
      ->check(count);
  app.add_option("--jobs", o.jobs,
                 "threads (results do not depend on it; default: hardware threads)")
      ->capture_default_str()
      ->check(rmdp::cli::jobs_value());
  app.add_option("--seed", o.seed, "master seed")
      ->capture_default_str()
      ->check(rmdp::cli::seed_value());
  app.add_option("--eval-every", o.eval_every,
                 "exact V^pi of Figure 1 after episode 1 and every k-th episode")
      ->capture_default_str()
      ->check(count);
  app.add_option("--window", o.window,
                 "centred moving-average window of the smoothed curves (Figures 3 and 4)")
      ->capture_default_str()
      ->check(count);
  app.add_option("--out", o.out, "output folder")
      ->capture_default_str()
      ->check(rmdp::cli::non_empty_path());
  app.add_option("--goals", o.goals, "the tasks: goal cells (at least 2, for leave-one-out reuse)")
      ->delimiter(',')
      ->capture_default_str()
      ->expected(2, 1000);
  app.add_option("--domain", o.domain, "the navigation domain file")
      ->capture_default_str()
      ->check(rmdp::cli::non_empty_path());
  app.add_option("--plot-scripts", o.plot_scripts, "folder of the gnuplot scripts figure*.gp")
      ->capture_default_str();
  app.add_option("--gnuplot", o.gnuplot, "the gnuplot program")->capture_default_str();
  app.add_option(
         "--explore-by", o.explore_by,
         "state predicates grouping abstract states for the abstract actions they explore, e.g. "
         "inRoom,inCorridor (docs/abstraction.md; default: none)")
      ->delimiter(',');
  app.add_flag("--no-plots", o.no_plots, "write the CSVs and the report, but draw no figures");
  app.add_option("--require", o.require, "exit with status 2 unless this claim holds (repeatable)")
      ->check(CLI::IsMember(claim_ids));
  app.footer(
      "Claims: abstract-faster, abstract-better-early, passive-beats-active, "
      "abstract-below-optimum, "
      "s2l-above-sarsa-early, s2l-accumulates-more, reuse-above-sarsa-early, "
      "reuse-above-s2l-early, "
      "concrete-dominates-late.");
  CLI11_PARSE(app, argc, argv);
  for (int i = 0; i < argc; ++i)
    o.command_line += (i ? " " : "") + std::string(i ? argv[i] : "rmdp_navigation_reproduction");

  try {
    return run(std::move(o));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
