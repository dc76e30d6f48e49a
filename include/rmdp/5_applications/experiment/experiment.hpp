#pragma once
// Repeated learning runs of one agent on one task (the experiments of Sections 3.3 and 5.2),
// on J threads with results independent of J.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::experiment {

/// The learners an experiment runs.
enum class Algorithm {
  sarsa,    ///< Sarsa(lambda), Algorithm 1 (the paper's "Concrete")
  active,   ///< active abstraction, Algorithm 2 ("Abs-active")
  passive,  ///< Sarsa(lambda) observed by passive abstraction, Algorithm 3 ("Abs-passive")
  s2l,      ///< S2L-RL, Algorithm 4 (with reuse when past policies are given)
};

/// "sarsa" | "active" | "passive" | "s2l", as the results' summary records the algorithm.
const char* to_string(Algorithm algorithm);

/// One experiment. The defaults are the paper's (Section 5.2).
struct ExperimentSettings {
  Algorithm algorithm = Algorithm::s2l;
  /// Both levels' Sarsa(lambda) parameters and S2L-RL's tau0 and delta_tau. The learners'
  /// discount is `discount` below: the runs replace parameters.sarsa.discount with it.
  agents::S2lParameters parameters;
  /// gamma of the learners; nullopt = the model's (TabularRmdp::discount(), the task's
  /// `discount`), the gamma that Equation 1's values of the evaluation use too.
  std::optional<double> discount;
  std::size_t episodes = 1000;           ///< K
  std::optional<std::size_t> max_steps;  ///< H; nullopt = the model's horizon
  std::size_t runs = 1;                  ///< R independent runs
  /// The number of the first run: the runs are first_run, ..., first_run + runs - 1, so R runs
  /// split into parts with consecutive first_run equal one R-run experiment.
  std::size_t first_run = 0;
  std::uint64_t seed = 1;  ///< master seed: run r uses derive_seed(seed, r)
  std::size_t jobs = 1;    ///< J threads (results do not depend on J)
  /// Evaluate the greedy policies exactly (Equation 1) after the first episode and after every
  /// k-th (episodes k-1, 2k-1, ...) and the last; 0 = never.
  std::size_t eval_every = 0;
  /// Bytes the results (episode records and final Q tables of every run) may take; 0 = the
  /// machine's physical memory. run_experiment refuses settings whose estimate exceeds it.
  std::size_t memory_budget = 0;
};

/// One run: its seed, every episode's statistics, and the learned tables.
struct RunResult {
  std::size_t run = 0;
  std::uint64_t seed = 0;
  std::vector<agents::EpisodeStatistics> episodes;
  /// Q_ab at the end (active, passive, s2l); empty (0 x 0) for sarsa.
  learn::QFunction abstract_q{0, 0};
  /// Q at the end (sarsa, passive, s2l); empty for active.
  learn::QFunction concrete_q{0, 0};
  /// S2L-RL's W_j and selection counts at the end (empty for the other algorithms).
  std::vector<double> policy_values;
  std::vector<std::size_t> policy_counts;
};

struct ExperimentResult {
  std::vector<RunResult> runs;  ///< in run order
  /// V* of the task (value iteration), computed when eval_every > 0.
  std::optional<double> optimal_value;
  double wall_seconds = 0.0;
  std::size_t total_steps() const;
};

/// Progress as reported to a callback: runs finished, episodes finished over all runs.
struct Progress {
  std::size_t runs_done = 0;
  std::size_t runs_total = 0;
  std::size_t episodes_done = 0;
  std::size_t episodes_total = 0;
  double elapsed_seconds = 0.0;
};
using ProgressCallback = std::function<void(const Progress&)>;

/// `settings` as the runs of the abstraction's task with `past_policies` past policies use them:
/// discount and parameters.sarsa.discount set to `discount` or else the model's gamma,
/// parameters.initial_temperature set to S2lParameters::initial_temperature_for(past_policies).
/// Everything else is kept (max_steps too). The results' files record these values.
ExperimentSettings effective_settings(const ExperimentSettings& settings,
                                      const model::TabularRmdp& model, std::size_t past_policies);

/// The bytes the results of `settings` on `abstraction` will take (estimated_result_bytes <=
/// memory_budget is checked before any run starts).
double estimated_result_bytes(const ExperimentSettings& settings,
                              const abstraction::Abstraction& abstraction);

/// Why run_one returned without a result.
enum class RunStop { finished, stopped };

/// Run number `run` alone on the calling thread, with exactly the result run_experiment gives for
/// it (seeded from derive_seed(settings.seed, run) only; settings.runs, first_run and jobs are not
/// used). Checks the settings as run_experiment does. `stop` is polled after every episode: when it
/// returns true the run is abandoned and std::nullopt returned. `after_episode` (may be empty) is
/// called after every episode.
std::optional<RunResult> run_one(const abstraction::Abstraction& abstraction,
                                 const ExperimentSettings& settings,
                                 const std::vector<agents::PastPolicy>& past, std::size_t run,
                                 const std::function<bool()>& stop = {},
                                 const std::function<void()>& after_episode = {});

/// V* of the abstraction's task (value iteration, Equation 1), as ExperimentResult::optimal_value.
double optimal_value(const abstraction::Abstraction& abstraction);

/// Runs settings.runs independent runs of the chosen agent on the abstraction's model, on
/// settings.jobs threads; run r (first_run <= r < first_run + runs) is seeded from
/// derive_seed(settings.seed, r) only, so the result
/// is bit-identical for every J. `past` (S2L-RL only) are the past abstract policies, bound to
/// this abstraction. `progress` is called (serialised, from worker threads) every few episodes.
/// `stop` (may be empty) is called after every episode by the thread that ran it: with jobs > 1
/// from the worker threads, several at once, so it must be thread-safe (e.g. read a
/// std::atomic<bool>). Once it has returned true, every worker ends after its current episode
/// (without asking again) and run_experiment throws rmdp::Stopped ("experiment stopped on request
/// after 1234 of 10000 episodes"); an exception it throws ends the workers the same way and is
/// thrown again. Throws rmdp::SettingsError on bad settings, before any run starts, naming the
/// setting as it is declared ("ExperimentSettings::runs must be at least 1, got 0"; the learners'
/// parameters as learn::validate and PolicySelector name them; "ExperimentSettings::memory_budget
/// ..." when the results would not fit); rmdp::Error when the threads cannot be started.
ExperimentResult run_experiment(const abstraction::Abstraction& abstraction,
                                const ExperimentSettings& settings,
                                const std::vector<agents::PastPolicy>& past = {},
                                const ProgressCallback& progress = {},
                                const std::function<bool()>& stop = {});

}  // namespace rmdp::experiment
