#include "rmdp/5_applications/experiment/study_runner.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>
#include <typeinfo>
#include <utility>

#include "part_keys.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/output.hpp"
#include "rmdp/5_applications/experiment/run_store.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"
#include "run_record.hpp"

namespace rmdp::experiment {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void validate(const Study& study, const StudyRunSettings& settings) {
  if (settings.out.empty()) throw SettingsError("StudyRunSettings::out", "is empty");
  if (settings.jobs == 0)
    throw SettingsError("StudyRunSettings::jobs", "must be at least 1, got 0");
  if (settings.shards == 0)
    throw SettingsError("StudyRunSettings::shards", "must be at least 1, got 0");
  if (settings.shard == 0 || settings.shard > settings.shards)
    throw SettingsError("StudyRunSettings::shard", "must be in [1, " +
                                                       std::to_string(settings.shards) + "], got " +
                                                       std::to_string(settings.shard));
  if (settings.stage && *settings.stage >= study.num_stages())
    throw SettingsError("StudyRunSettings::stage", "must be below the study's number of stages, " +
                                                       std::to_string(study.num_stages()) +
                                                       ", got " + std::to_string(*settings.stage));
}

/// Where a source run's folder is: its own study's output folder or this one.
const fs::path& source_folder(const SourceRun& source, const fs::path& out) {
  return source.results.empty() ? out : source.results;
}

std::string describe(const RunSpec& run) {
  return "run " + run.id + " (part \"" + run.part + "\", task " + std::to_string(run.task) +
         ", run " + std::to_string(run.run) + ")";
}

/// Source runs of other experiments must be there before anything starts: no later stage of this
/// study would produce them.
void check_external_sources(const Study& study, const std::vector<std::size_t>& todo) {
  for (const std::size_t i : todo) {
    const RunSpec& run = study.runs[i];
    for (const SourceRun& source : run.sources) {
      if (source.results.empty()) continue;
      if (!run_is_finished(source.results, source.id))
        throw Error(describe(run) + " reuses run " + source.id + " (task " +
                    std::to_string(source.task) + ", run " + std::to_string(source.run) +
                    ") of the study in \"" + source.results.string() +
                    "\", which is not there: run that study first");
    }
  }
}

std::string abstraction_key(std::size_t task, const abstraction::AbstractionSettings& s) {
  std::ostringstream key;
  key << task << '|';
  if (s.abstracted_types)
    for (const std::string& t : *s.abstracted_types) key << t << ',';
  else
    key << '*';
  key << '|';
  for (const std::string& p : s.left_out_predicates) key << p << ',';
  key << '|';
  for (const std::string& p : s.explore_by) key << p << ',';
  key << '|' << s.explore_all << '|';
  for (const abstraction::ExploreExclusion& e : s.explore_except) key << to_string(e) << ',';
  key << '|' << to_string(s.semantics) << '|' << to_string(s.substitution) << '|'
      << to_string(s.action_variables);
  return key.str();
}

/// Compiled tasks, their abstractions and V*, each made once and only when a run needs it. Each
/// task is loaded and compiled in its own confined child process, one after the other.
class Preparation {
 public:
  Preparation(const Study& study, const StudyRunSettings& settings)
      : study_(study), settings_(settings) {}

  const domain::CompiledTask& task(std::size_t t) {
    auto found = tasks_.find(t);
    if (found != tasks_.end()) return *found->second;
    const StudyTask& st = study_.tasks.at(t);
    const domain::TaskAssignment assignment(st.parameters.begin(), st.parameters.end());
    domain::CompiledFile file = domain::compile_file_confined(
        st.domain_file.string(), assignment, settings_.compile, settings_.confinement);
    auto compiled = std::make_unique<domain::CompiledTask>(std::move(file.task));
    return *tasks_.emplace(t, std::move(compiled)).first->second;
  }

  const abstraction::Abstraction& abstraction(const RunSpec& run) {
    const std::string key = abstraction_key(run.task, run.abstraction);
    auto found = abstractions_.find(key);
    if (found != abstractions_.end()) return *found->second;
    auto made = std::make_unique<abstraction::Abstraction>(
        abstraction::abstract_task(task(run.task), run.abstraction));
    return *abstractions_.emplace(key, std::move(made)).first->second;
  }

  /// A source run's policy file, read once however many target tasks bind it.
  const transfer::AbstractPolicyRecord& policy_record(const fs::path& file) {
    auto found = records_.find(file.string());
    if (found != records_.end()) return found->second;
    return records_.emplace(file.string(), transfer::load_policy_file(file)).first->second;
  }

  double optimal(const RunSpec& run) {
    auto found = optimal_.find(run.task);
    if (found != optimal_.end()) return found->second;
    return optimal_.emplace(run.task, optimal_value(abstraction(run))).first->second;
  }

 private:
  const Study& study_;
  const StudyRunSettings& settings_;
  std::map<std::size_t, std::unique_ptr<domain::CompiledTask>> tasks_;
  std::map<std::string, std::unique_ptr<abstraction::Abstraction>> abstractions_;
  std::map<std::size_t, double> optimal_;
  std::map<std::string, transfer::AbstractPolicyRecord> records_;
};

/// One run ready to start: everything it reads is made, and its past policies bound.
struct Job {
  const RunSpec* run = nullptr;
  const domain::CompiledTask* task = nullptr;
  const abstraction::Abstraction* abstraction = nullptr;
  ExperimentSettings settings;   ///< as run_one takes them (the task's discount filled in)
  ExperimentSettings effective;  ///< as run.json records them (max_steps filled in too)
  std::vector<agents::PastPolicy> past;
  RunTaskFacts facts;
};

Job prepare_job(const RunSpec& run, Preparation& preparation, const fs::path& out) {
  Job job;
  job.run = &run;
  job.task = &preparation.task(run.task);
  job.abstraction = &preparation.abstraction(run);
  for (const SourceRun& source : run.sources) {
    const fs::path file =
        run_folder(source_folder(source, out), source.id) / "abstract_policy.json";
    job.past.push_back(transfer::bind_past_policy(preparation.policy_record(file), *job.abstraction,
                                                  job.task->domain_name, file)
                           .policy);
  }
  // A run's own discount is in its learner's parameters (RunSpec::discount_from_task).
  ExperimentSettings settings = run.settings;
  settings.discount.reset();
  if (!run.discount_from_task) settings.discount = run.settings.parameters.sarsa.discount;
  job.settings = effective_settings(settings, job.task->model, job.past.size());
  job.effective = job.settings;
  job.effective.max_steps = run.settings.max_steps.value_or(job.task->model.horizon());
  job.facts.domain = job.task->domain_name;
  job.facts.num_states = job.abstraction->num_states();
  job.facts.num_abstract_states = job.abstraction->num_abstract_states();
  job.facts.num_abstract_actions = job.abstraction->num_abstract_actions();
  if (run.settings.eval_every != 0) job.facts.optimal_value = preparation.optimal(run);
  return job;
}

/// Where a run is in the study, as its errors say it: the part, the task and its parameters, the
/// run number.
std::string run_context(const Study& study, const RunSpec& run) {
  std::string text = "part \"" + run.part + "\", task " + std::to_string(run.task);
  const Assignments& parameters = study.tasks.at(run.task).parameters;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    text += (i == 0 ? " (" : ", ") + parameters[i].first + "=" + parameters[i].second;
  if (!parameters.empty()) text += ")";
  return text + ", run " + std::to_string(run.run);
}

/// `problem` with the settings it names in parentheses, "(AbstractionSettings::explore_all)",
/// written as the experiment file's keys, "(explore_all)".
std::string with_key_names(std::string problem, const std::vector<std::string>& keys) {
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  for (const std::string& key : keys) {
    const std::string qualified = "::" + key;
    for (std::size_t at = problem.find(qualified); at != std::string::npos;
         at = problem.find(qualified, at + 1)) {
      const std::size_t end = at + qualified.size();
      if (end < problem.size() && is_name(problem[end])) continue;  // a longer name
      std::size_t open = at;
      while (open > 0 && (is_name(problem[open - 1]) || problem[open - 1] == ':')) --open;
      if (open == 0 || problem[open - 1] != '(' || open == at) continue;
      problem.erase(open, at + 2 - open);
      at = open;
    }
  }
  return problem;
}

/// Rethrows the error being handled, made while preparing or learning `run`, with the run's
/// place in the study; a setting the experiment file gives is named by its key there
/// ("algorithm[1].explore_by"), not by the library's settings name.
[[noreturn]] void rethrow_for_run(const Study& study, const RunSpec& run) {
  const std::string where = " (" + run_context(study, run) + ")";
  try {
    throw;
  } catch (const SettingsError& e) {
    const auto colon = e.setting().rfind("::");
    const std::string field =
        colon == std::string::npos ? e.setting() : e.setting().substr(colon + 2);
    const std::vector<std::string>& keys = detail::parameter_keys();
    const auto part = std::find_if(study.parts.begin(), study.parts.end(),
                                   [&](const StudyPart& p) { return p.name == run.part; });
    if (std::find(keys.begin(), keys.end(), field) == keys.end() || part == study.parts.end())
      throw Error(e.what() + where);
    throw Error(study.file.string() + ": algorithm[" +
                std::to_string(static_cast<std::size_t>(part - study.parts.begin())) + "]." +
                field + ": " + with_key_names(e.problem(), keys) + where);
  } catch (const Error& e) {
    // A located diagnostic (a domain file's error, a confined compile's) keeps its type and
    // form; the run's place comes with it as the outer error.
    if (typeid(e) != typeid(Error)) std::throw_with_nested(Error("in " + run_context(study, run)));
    throw Error(e.what() + where);
  }
}

/// The files of a finished run, run.json last.
std::vector<RunFile> run_files(const Study& study, const Job& job, RunResult result,
                               const StudyRunSettings& settings, double wall_seconds) {
  const RunSpec& run = *job.run;
  std::vector<RunFile> files;
  ExperimentResult one;
  one.runs.push_back(std::move(result));
  const RunResult& r = one.runs.front();
  std::ostringstream csv;
  write_episodes_csv(csv, one);
  files.push_back({"episodes.csv", csv.str()});
  if (run.save_abstract_policy && r.abstract_q.num_states() != 0)
    files.push_back({"abstract_policy.json",
                     transfer::policy_file_text(
                         transfer::make_policy_record(*job.abstraction, r.abstract_q,
                                                      job.task->domain_name, job.task->parameters),
                         run_folder(settings.out, run.id) / "abstract_policy.json")});
  if (run.save_q && r.concrete_q.num_states() != 0)
    files.push_back({"q.csv", q_csv(job.task->model, r.concrete_q)});
  files.push_back(
      {"provenance.json", provenance_json(settings.command, settings.shard, settings.shards,
                                          settings.jobs, wall_seconds, study.file)});
  std::vector<std::string> names;
  for (const RunFile& file : files) names.push_back(file.name);
  files.push_back({"run.json", run_json(study, run, job.effective, job.facts, r, names)});
  return files;
}

/// Runs the jobs on `threads` threads, publishing each when it ends.
class StageRunner {
 public:
  StageRunner(const Study& study, const StudyRunSettings& settings, const std::atomic<bool>& stop,
              const StudyProgressCallback& progress, StudyProgress& state, StudyRunOutcome& outcome,
              Clock::time_point start)
      : study_(study),
        settings_(settings),
        stop_(stop),
        progress_(progress),
        state_(state),
        outcome_(outcome),
        start_(start) {}

  void run(const std::vector<Job>& jobs) {
    jobs_ = &jobs;
    next_.store(0);
    const std::size_t threads = std::min(settings_.jobs, jobs.size());
    if (threads <= 1) {
      work();
    } else {
      std::vector<std::jthread> pool;
      pool.reserve(threads);
      try {
        for (std::size_t t = 0; t < threads; ++t) pool.emplace_back([this] { work(); });
      } catch (const std::system_error& e) {
        failed_.store(true);
        const std::size_t started = pool.size();
        pool.clear();
        throw Error("study: cannot start thread " + std::to_string(started + 1) + " of " +
                    std::to_string(threads) + ": " + e.what());
      }
    }
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  void work() {
    try {
      for (std::size_t i;
           !stop_.load() && !failed_.load() && (i = next_.fetch_add(1)) < jobs_->size();)
        run_job((*jobs_)[i]);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
      failed_.store(true);
    }
  }

  void run_job(const Job& job) {
    const Clock::time_point begin = Clock::now();
    std::optional<RunResult> result;
    try {
      result = run_one(*job.abstraction, job.settings, job.past, job.run->run,
                       [this] { return stop_.load(); });
    } catch (...) {
      rethrow_for_run(study_, *job.run);
    }
    if (!result) return;  // stopped: abandoned, nothing written
    const double wall = seconds_since(begin);
    // Persistence is everything after the learning: the files' text and their publication.
    const Clock::time_point publish_start = Clock::now();
    publish_run(settings_.out, job.run->id,
                run_files(study_, job, std::move(*result), settings_, wall), settings_.sync);
    const double publishing = seconds_since(publish_start);
    const std::lock_guard<std::mutex> lock(mutex_);
    outcome_.persistence_seconds += publishing;
    ++outcome_.finished_now;
    ++state_.runs_done;
    state_.elapsed_seconds = seconds_since(start_);
    if (progress_) progress_(state_);
  }

  const Study& study_;
  const StudyRunSettings& settings_;
  const std::atomic<bool>& stop_;
  const StudyProgressCallback& progress_;
  StudyProgress& state_;
  StudyRunOutcome& outcome_;
  Clock::time_point start_;
  const std::vector<Job>* jobs_ = nullptr;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr failure_;
};

}  // namespace

std::vector<std::size_t> shard_runs(const Study& study, std::size_t shard, std::size_t shards,
                                    std::optional<std::size_t> stage) {
  if (shards == 0) throw SettingsError("StudyRunSettings::shards", "must be at least 1, got 0");
  if (shard == 0 || shard > shards)
    throw SettingsError("StudyRunSettings::shard", "must be in [1, " + std::to_string(shards) +
                                                       "], got " + std::to_string(shard));
  // Dealt round-robin within each stage, so a shard gets its share of every stage (a stage's runs
  // wait for the previous stage's) and its runs are the same whether one stage or all are asked.
  std::map<std::size_t, std::size_t> position;
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    const std::size_t s = study.runs[i].stage;
    const std::size_t p = position[s]++;
    if (stage && s != *stage) continue;
    if (p % shards == shard - 1) mine.push_back(i);
  }
  return mine;
}

StudyRunOutcome run_study(const Study& study, const StudyRunSettings& settings,
                          const std::atomic<bool>& stop, const StudyProgressCallback& progress) {
  const Clock::time_point start = Clock::now();
  validate(study, settings);
  check_study_folder(study, settings.out, settings.new_study);

  StudyRunOutcome outcome;
  std::vector<std::size_t> todo, shard_done;
  for (const std::size_t i : shard_runs(study, settings.shard, settings.shards, settings.stage)) {
    if (run_is_finished(settings.out, study.runs[i].id))
      shard_done.push_back(i);
    else
      todo.push_back(i);
  }
  outcome.already_finished = shard_done.size();
  check_external_sources(study, todo);
  open_study_folder(study, settings.out);
  // A folder counted as finished that a power loss left incomplete (its files were renamed into
  // place before the kernel wrote them back) is removed and its run done again.
  for (std::size_t k = 0; k < shard_done.size(); ++k) {
    const std::size_t i = shard_done[k];
    if (run_folder_complete(settings.out, study.runs[i].id)) continue;
    remove_run_folder(settings.out, study.runs[i].id);
    ++outcome.damaged;
    --outcome.already_finished;
    todo.push_back(i);
  }
  std::sort(todo.begin(), todo.end());

  StudyProgress state;
  state.runs_total = todo.size();
  if (progress) progress(state);
  Preparation preparation(study, settings);
  StageRunner runner(study, settings, stop, progress, state, outcome, start);
  // study.runs are in stage order, and so is todo: each stage starts when this shard's runs of
  // the previous one are done, and takes the runs whose sources are there by then.
  for (std::size_t begin = 0; begin < todo.size() && !stop.load();) {
    const std::size_t stage = study.runs[todo[begin]].stage;
    std::size_t end = begin;
    while (end < todo.size() && study.runs[todo[end]].stage == stage) ++end;
    std::vector<Job> jobs;
    for (std::size_t k = begin; k < end && !stop.load(); ++k) {
      const RunSpec& run = study.runs[todo[k]];
      const bool ready = std::all_of(run.sources.begin(), run.sources.end(), [&](const auto& s) {
        return run_is_finished(source_folder(s, settings.out), s.id);
      });
      if (!ready) {
        ++outcome.waiting;
        continue;
      }
      try {
        jobs.push_back(prepare_job(run, preparation, settings.out));
      } catch (...) {
        rethrow_for_run(study, run);
      }
    }
    runner.run(jobs);
    begin = end;
  }
  outcome.stopped = stop.load();
  outcome.remaining = todo.size() - outcome.finished_now;
  outcome.wall_seconds = seconds_since(start);
  return outcome;
}

}  // namespace rmdp::experiment
