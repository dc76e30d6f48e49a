#include "rmdp/5_applications/experiment/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include <unistd.h>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/4_learning/agents/active_abstraction.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::experiment {

const char* to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::sarsa:
      return "sarsa";
    case Algorithm::active:
      return "active";
    case Algorithm::passive:
      return "passive";
    case Algorithm::s2l:
      return "s2l";
  }
  return "?";
}

std::size_t ExperimentResult::total_steps() const {
  std::size_t steps = 0;
  for (const RunResult& run : runs)
    for (const agents::EpisodeStatistics& e : run.episodes) steps += e.steps;
  return steps;
}

double estimated_result_bytes(const ExperimentSettings& settings,
                              const abstraction::Abstraction& abstraction) {
  // What every run keeps until the end: its episode records and its final Q tables (as doubles).
  const double q_entries = static_cast<double>(abstraction.num_states()) *
                               static_cast<double>(abstraction.model().num_actions()) +
                           static_cast<double>(abstraction.num_abstract_states()) *
                               static_cast<double>(abstraction.num_abstract_actions());
  const double per_run = static_cast<double>(settings.episodes) *
                             static_cast<double>(sizeof(agents::EpisodeStatistics)) +
                         q_entries * static_cast<double>(sizeof(double)) +
                         static_cast<double>(sizeof(RunResult));
  return static_cast<double>(settings.runs) * per_run;
}

namespace {

using Clock = std::chrono::steady_clock;

double physical_memory() {
  return static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
         static_cast<double>(::sysconf(_SC_PAGESIZE));
}

bool evaluated(std::size_t episode, const ExperimentSettings& settings) {
  const std::size_t k = settings.eval_every;
  return k != 0 && (episode == 0 || (episode + 1) % k == 0 || episode + 1 == settings.episodes);
}

std::string size_text(double bytes) {
  if (bytes < 1048576.0) return std::to_string(static_cast<unsigned long long>(bytes)) + " bytes";
  return std::to_string(static_cast<unsigned long long>(bytes / 1048576.0)) + " MB";
}

void require_at_least_one(const char* field, std::size_t value) {
  if (value == 0)
    throw SettingsError(std::string("ExperimentSettings::") + field, "must be at least 1, got 0");
}

/// `probe_learners`: construct the learners once to check their parameter ranges. run_one does not
/// need it: it constructs the learner at once on the calling thread, which throws the same errors.
void validate(const abstraction::Abstraction& abstraction, const ExperimentSettings& settings,
              const std::vector<agents::PastPolicy>& past, bool probe_learners = true) {
  require_at_least_one("episodes", settings.episodes);
  require_at_least_one("runs", settings.runs);
  require_at_least_one("jobs", settings.jobs);
  if (settings.first_run > std::numeric_limits<std::size_t>::max() - settings.runs)
    throw SettingsError("ExperimentSettings::first_run",
                        "+ runs must stay below 2^64, got " + std::to_string(settings.first_run));
  if (settings.max_steps) require_at_least_one("max_steps", *settings.max_steps);
  if (settings.discount) {
    learn::SarsaLambdaParameters probe;
    probe.discount = *settings.discount;
    try {
      learn::validate(probe);
    } catch (const SettingsError& e) {
      throw SettingsError("ExperimentSettings::discount", e.problem());
    }
  }
  learn::validate(settings.parameters.sarsa);
  if (!past.empty() && settings.algorithm != Algorithm::s2l)
    throw SettingsError(
        "ExperimentSettings::algorithm",
        std::string("must be s2l to reuse past policies, got ") + to_string(settings.algorithm));
  const double need = estimated_result_bytes(settings, abstraction);
  const double budget =
      settings.memory_budget != 0 ? static_cast<double>(settings.memory_budget) : physical_memory();
  if (budget > 0 && need > budget)
    throw SettingsError(
        "ExperimentSettings::memory_budget",
        "of " + size_text(budget) + (settings.memory_budget == 0 ? " (the machine's memory)" : "") +
            " is less than the results of runs x episodes = " + std::to_string(settings.runs) +
            " x " + std::to_string(settings.episodes) + " would take (about " + size_text(need) +
            ")");
  // Parameter ranges are checked by constructing the learners once, before any thread starts.
  if (!probe_learners) return;
  if (settings.algorithm == Algorithm::s2l || settings.algorithm == Algorithm::passive) {
    const agents::S2lRl probe(abstraction, settings.parameters, past);
  } else {
    const learn::SarsaLambda probe(1, 1, settings.parameters.sarsa);
  }
}

/// Everything one run needs, seeded from its own seed only.
class Run {
 public:
  Run(const abstraction::Abstraction& abstraction, const ExperimentSettings& settings,
      const std::vector<agents::PastPolicy>& past, std::size_t index)
      : abstraction_(abstraction), settings_(settings), past_(past) {
    result_.run = index;
    result_.seed = derive_seed(settings.seed, index);
  }

  /// The run's result, or nullopt when `after_episode` asked to stop (it returns true to stop).
  template <typename Step>
  std::optional<RunResult> execute(Step&& after_episode) {
    const model::TabularRmdp& model = abstraction_.model();
    // Kept for the run: its greedy policies repeat, and so do their LU analyses.
    eval::PolicyEvaluator evaluator(model);
    model::TabularEnvironment env(model, derive_seed(result_.seed, 0));
    if (settings_.max_steps) env.set_horizon(*settings_.max_steps);
    Rng rng(derive_seed(result_.seed, 1));
    result_.episodes.reserve(settings_.episodes);

    switch (settings_.algorithm) {
      case Algorithm::sarsa: {
        learn::SarsaLambda learner(model.num_states(), model.num_actions(),
                                   settings_.parameters.sarsa);
        for (std::size_t e = 0; e < settings_.episodes; ++e) {
          const learn::EpisodeRecord record = learner.run_episode(env, rng);
          agents::EpisodeStatistics statistics;
          statistics.steps = record.steps;
          statistics.total_reward = record.total_reward;
          statistics.discounted_return = record.discounted_return;
          statistics.goal_reached = record.goal_reached;
          statistics.truncated = record.truncated;
          if (evaluated(e, settings_))
            statistics.concrete_value =
                agents::policy_value(evaluator, agents::greedy_distribution(model, learner.q()));
          if (finish(e, statistics, after_episode)) return std::nullopt;
        }
        result_.concrete_q = learner.q();
        break;
      }
      case Algorithm::active: {
        abstraction::AbstractEnvironment<model::TabularEnvironment> abstract_env(
            abstraction_, env, derive_seed(result_.seed, 2));
        abstract_env.reset(derive_seed(result_.seed, 0));
        agents::ActiveAbstraction learner(abstraction_, settings_.parameters.sarsa);
        for (std::size_t e = 0; e < settings_.episodes; ++e) {
          agents::EpisodeStatistics statistics = learner.run_episode(abstract_env, rng);
          if (evaluated(e, settings_))
            statistics.abstract_value = agents::policy_value(
                evaluator, agents::grounded_abstract_distribution(abstraction_, learner.q()));
          if (finish(e, statistics, after_episode)) return std::nullopt;
        }
        result_.abstract_q = learner.q();
        break;
      }
      case Algorithm::passive:
      case Algorithm::s2l: {
        const bool select = settings_.algorithm == Algorithm::s2l;
        agents::S2lRl learner(abstraction_, settings_.parameters,
                              select ? past_ : std::vector<agents::PastPolicy>{});
        for (std::size_t e = 0; e < settings_.episodes; ++e) {
          agents::EpisodeStatistics statistics =
              select ? learner.run_episode(env, rng) : learner.run_episode_following(env, 0, rng);
          if (evaluated(e, settings_)) {
            statistics.concrete_value = agents::policy_value(
                evaluator, agents::greedy_distribution(model, learner.concrete().q()));
            statistics.abstract_value = agents::policy_value(
                evaluator,
                agents::grounded_abstract_distribution(abstraction_, learner.abstract_level().q()));
          }
          if (finish(e, statistics, after_episode)) return std::nullopt;
        }
        result_.concrete_q = learner.concrete().q();
        result_.abstract_q = learner.abstract_level().q();
        if (select) {
          for (std::size_t j = 0; j < learner.num_policies(); ++j) {
            result_.policy_values.push_back(learner.selector().value(j));
            result_.policy_counts.push_back(learner.selector().count(j));
          }
        }
        break;
      }
    }
    return std::move(result_);
  }

 private:
  template <typename Step>
  bool finish(std::size_t episode, agents::EpisodeStatistics& statistics, Step& after_episode) {
    statistics.episode = episode;
    result_.episodes.push_back(statistics);
    return after_episode();
  }

  const abstraction::Abstraction& abstraction_;
  const ExperimentSettings& settings_;
  const std::vector<agents::PastPolicy>& past_;
  RunResult result_;
};

}  // namespace

ExperimentSettings effective_settings(const ExperimentSettings& settings,
                                      const model::TabularRmdp& model, std::size_t past_policies) {
  ExperimentSettings effective = settings;
  effective.discount = settings.discount.value_or(model.discount());
  effective.parameters.sarsa.discount = *effective.discount;
  effective.parameters.initial_temperature =
      settings.parameters.initial_temperature_for(past_policies);
  return effective;
}

std::optional<RunResult> run_one(const abstraction::Abstraction& abstraction,
                                 const ExperimentSettings& settings,
                                 const std::vector<agents::PastPolicy>& past, std::size_t run,
                                 const std::function<bool()>& stop,
                                 const std::function<void()>& after_episode) {
  ExperimentSettings one = effective_settings(settings, abstraction.model(), past.size());
  one.runs = 1;
  one.first_run = 0;
  one.jobs = 1;
  validate(abstraction, one, past, /*probe_learners=*/false);
  return Run(abstraction, one, past, run).execute([&] {
    if (after_episode) after_episode();
    return stop && stop();
  });
}

double optimal_value(const abstraction::Abstraction& abstraction) {
  return eval::initial_value(abstraction.model(),
                             eval::value_iteration(abstraction.model()).values);
}

ExperimentResult run_experiment(const abstraction::Abstraction& abstraction,
                                const ExperimentSettings& given_settings,
                                const std::vector<agents::PastPolicy>& past,
                                const ProgressCallback& progress,
                                const std::function<bool()>& stop) {
  const ExperimentSettings settings =
      effective_settings(given_settings, abstraction.model(), past.size());
  validate(abstraction, settings, past);
  const Clock::time_point start = Clock::now();
  ExperimentResult result;
  result.runs.resize(settings.runs);

  std::atomic<std::size_t> next_run{0};
  std::atomic<std::size_t> runs_done{0};
  std::atomic<std::size_t> episodes_done{0};
  std::mutex report_mutex;
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  // Set once stop returned true or threw: every worker then ends after its current episode.
  std::atomic<bool> halted{false};

  const auto report = [&] {
    if (!progress) return;
    const std::lock_guard<std::mutex> lock(report_mutex);
    Progress p;
    p.runs_done = runs_done.load();
    p.runs_total = settings.runs;
    p.episodes_done = episodes_done.load();
    p.episodes_total = settings.runs * settings.episodes;
    p.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    progress(p);
  };

  // After an episode: whether the worker ends here.
  const auto halt = [&] {
    if (!stop) return false;
    if (halted.load()) return true;
    try {
      if (!stop()) return false;
    } catch (...) {
      halted.store(true);
      throw;
    }
    halted.store(true);
    return true;
  };

  const auto worker = [&] {
    try {
      for (std::size_t r;
           !failed.load() && !halted.load() && (r = next_run.fetch_add(1)) < settings.runs;) {
        std::size_t since_report = 0;
        std::optional<RunResult> run =
            Run(abstraction, settings, past, settings.first_run + r).execute([&] {
              episodes_done.fetch_add(1, std::memory_order_relaxed);
              if (++since_report == 50) {
                since_report = 0;
                report();
              }
              return halt();
            });
        if (!run) break;
        result.runs[r] = std::move(*run);
        runs_done.fetch_add(1);
        report();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(report_mutex);
      if (!failure) failure = std::current_exception();
      failed.store(true);
    }
  };

  const std::size_t threads = std::min(settings.jobs, settings.runs);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    pool.reserve(threads);
    try {
      for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      // The threads already started stop after their current run; the pool joins them.
      failed.store(true);
      const std::size_t started = pool.size();
      pool.clear();
      throw Error("experiment: cannot start thread " + std::to_string(started + 1) + " of " +
                  std::to_string(threads) + " (jobs = " + std::to_string(settings.jobs) +
                  "): " + e.what());
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (halted.load())
    throw Stopped("experiment stopped on request after " + std::to_string(episodes_done.load()) +
                  " of " + std::to_string(settings.runs * settings.episodes) + " episodes");

  if (settings.eval_every != 0) result.optimal_value = optimal_value(abstraction);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace rmdp::experiment
