// `rmdp run EXPERIMENT.toml [-o DIR] [-j J] [--shard I/N] [--stage S] [--new-study]
// [--set KEY=VALUE]... [--slurm [--shards N] [--slurm-option OPT]... [--submit]]
// [--progress | --no-progress]`: runs a study, every run persisted as it ends, or writes it as
// SLURM job arrays (docs/experiments.md, docs/cli.md).

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <tuple>
#include <typeinfo>
#include <vector>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "progress_line.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/run_store.hpp"
#include "rmdp/5_applications/experiment/slurm_job.hpp"
#include "rmdp/5_applications/experiment/study_runner.hpp"
#include "setting_flags.hpp"
#include "shipped_data.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

// Set by the SIGINT/SIGTERM handler, which does nothing else: the runner polls it between
// episodes, so the process stops at a point where no file is being written.
std::atomic<bool> stop_requested{false};
std::atomic<int> stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

// A second signal ends the process at once (the default action, after ending the progress line):
// runs that were not published are lost, published ones never are.
extern "C" void request_stop(int signal_number) {
  if (stop_requested.load()) {
    end_progress_line_from_signal();
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
    return;
  }
  stop_signal.store(signal_number);
  stop_requested.store(true);
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

struct RunCommandOptions {
  CompileLimitOptions limits;
  std::string experiment;
  std::string output;
  std::size_t jobs = 1;
  std::string shard;  ///< "I/N"
  std::optional<std::size_t> stage;
  bool new_study = false;
  bool sync = false;
  std::vector<std::string> set;  ///< "KEY=VALUE" overrides, in order
  bool progress = false;
  bool no_progress = false;
  bool slurm = false;
  std::size_t slurm_shards = 4;
  std::vector<std::string> slurm_options;
  bool submit = false;
};

/// "I/N" with 1 <= I <= N, or nothing.
std::optional<std::pair<std::size_t, std::size_t>> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  std::size_t shard = 0, shards = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [a, ea] = std::from_chars(begin, begin + slash, shard);
  const auto [b, eb] = std::from_chars(begin + slash + 1, end, shards);
  if (ea != std::errc() || a != begin + slash || eb != std::errc() || b != end || slash == 0 ||
      slash + 1 == text.size())
    return std::nullopt;
  return std::pair{shard, shards};
}

CLI::Validator shard_value() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const auto shard = parse_shard(text);
        if (!shard) return "expected I/N, shard I of N (e.g. 2/4), got " + text.substr(0, 40);
        if (shard->second == 0 || shard->first == 0 || shard->first > shard->second)
          return "expected I/N with 1 <= I <= N, got " + text.substr(0, 40);
        return {};
      },
      "");  // unnamed: CLI11 would append a name to the type name in --help ("I/N:I/N")
}

CLI::Validator override_value() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const auto equals = text.find('=');
        if (equals == std::string::npos || equals == 0)
          return "expected KEY=VALUE (e.g. --set experiment.runs=8), got " + text.substr(0, 40);
        return {};
      },
      "");
}

std::vector<experiment::ExperimentOverride> overrides_of(const std::vector<std::string>& set) {
  std::vector<experiment::ExperimentOverride> overrides;
  for (const std::string& item : set) {
    const auto equals = item.find('=');
    overrides.push_back({item.substr(0, equals), item.substr(equals + 1)});
  }
  return overrides;
}

/// Progress: runs done, ETA.
void show_progress(ProgressLine& line, const experiment::StudyProgress& p) {
  const bool last = p.runs_done == p.runs_total;
  if (!line.due(last)) return;
  const double eta = p.runs_done > 0 ? p.elapsed_seconds / static_cast<double>(p.runs_done) *
                                           static_cast<double>(p.runs_total - p.runs_done)
                                     : 0.0;
  char text[160];
  std::snprintf(text, sizeof text, "rmdp run: runs %zu/%zu, %.0f s, ETA %.0f s   ", p.runs_done,
                p.runs_total, p.elapsed_seconds, eta);
  line.show(text, last);
}

/// Prints the error in flight in terms of this command's flags: StudyRunSettings and
/// SlurmJobSettings fields as their flags; the learners' settings (they come from the experiment
/// file, whose reader names the key) as the library names them.
void report_run_error(const RunCommandOptions& options) {
  try {
    throw;
  } catch (const experiment::ExperimentFileError& e) {
    if (e.override_number() == 0 || e.override_number() > options.set.size()) {
      std::cerr << "rmdp: error: " << e.what() << "\n";
      return;
    }
    // "FILE: override N (KEY): PROBLEM" as the flag that gave it: "--set KEY=VALUE: PROBLEM".
    const std::string what = e.what();
    const std::string marker = "(" + e.key() + "): ";
    const auto at = what.find(marker);
    std::cerr << "rmdp: error: --set " << options.set[e.override_number() - 1] << ": "
              << (at == std::string::npos ? what : what.substr(at + marker.size())) << "\n";
  } catch (const SettingsError& e) {
    const bool ours = e.setting().starts_with("StudyRunSettings::") ||
                      e.setting().starts_with("SlurmJobSettings::");
    std::cerr << "rmdp: error: " << (ours ? settings_message(e.setting(), e.problem()) : e.what())
              << "\n";
  } catch (const Error& e) {
    // A run's located diagnostic, printed as it is, then the run it stopped (the library says
    // "in part ..., task ..., run ...").
    if (const auto* nested = dynamic_cast<const std::nested_exception*>(&e)) {
      try {
        nested->rethrow_nested();
      } catch (...) {
        report_current_exception(std::cerr);
      }
      std::cerr << "rmdp: note: " << e.what() << "\n";
      return;
    }
    if (typeid(e) == typeid(Error))
      std::cerr << "rmdp: error: " << with_flag_names(e.what()) << "\n";
    else
      report_current_exception(std::cerr);
  } catch (...) {
    report_current_exception(std::cerr);
  }
}

/// The command line as a shell reads it back: arguments with other characters single-quoted.
std::string shell_words(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& word : words) {
    if (!line.empty()) line += ' ';
    const bool plain = !word.empty() && word.find_first_not_of(
                                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                            "0123456789_./=:,@%+-") == std::string::npos;
    if (plain) {
      line += word;
      continue;
    }
    line += '\'';
    for (char c : word) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

std::filesystem::path absolute_path(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return ec ? path : absolute.lexically_normal();
}

// The array tasks run this very program, by the path the kernel knows it by.
std::filesystem::path this_program() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the rmdp executable (/proc/self/exe): " + ec.message());
  return self;
}

int write_slurm(const RunCommandOptions& o, const experiment::Study& study,
                const std::filesystem::path& out) {
  // The manifest is written now, so that every array task finds the study it belongs to (a new
  // one with --new-study) and none needs --new-study itself.
  experiment::check_study_folder(study, out, o.new_study);
  experiment::open_study_folder(study, out);
  experiment::SlurmJobSettings settings;
  settings.rmdp = this_program();
  settings.experiment_file = absolute_path(o.experiment);
  settings.out = absolute_path(out);
  settings.shards = o.slurm_shards;
  settings.stages = study.num_stages();
  settings.jobs = o.jobs;
  settings.sbatch_options = o.slurm_options;
  // The tasks must read the study as this process did: with the same overrides.
  for (const std::string& item : o.set)
    settings.run_arguments.insert(settings.run_arguments.end(), {"--set", item});
  if (o.sync) settings.run_arguments.push_back("--sync");
  // ... and compile its tasks under the same limits.
  const auto shortest = [](double value) {
    char buffer[32];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
  };
  settings.run_arguments.insert(
      settings.run_arguments.end(),
      {"--time-limit", shortest(o.limits.time_limit_seconds), "--memory-limit",
       shortest(o.limits.memory_limit_mb), "--max-states", std::to_string(o.limits.max_states)});
  if (o.limits.compile_threads != 0)  // else the default: every core of the node
    settings.run_arguments.insert(settings.run_arguments.end(),
                                  {"--compile-threads", std::to_string(o.limits.compile_threads)});
  const std::vector<std::filesystem::path> scripts = experiment::write_slurm_scripts(settings);
  for (const auto& script : scripts) std::cout << "wrote " << script.string() << "\n";
  if (!o.submit) {
    std::cout << "submit them in order, each after the previous one succeeded, or run again with "
                 "--submit\n";
    return exit_ok;
  }
  const std::vector<std::string> ids = experiment::submit_slurm_scripts(scripts);
  for (std::size_t k = 0; k < ids.size(); ++k)
    std::cout << "submitted stage " << k << " as job " << ids[k] << "\n";
  std::cout << "when they are done: rmdp report " << out.string() << "\n";
  return exit_ok;
}

int run_locally(const RunCommandOptions& o, const experiment::Study& study,
                const std::filesystem::path& out, const std::string& command) {
  experiment::StudyRunSettings settings;
  settings.out = out;
  settings.jobs = o.jobs;
  if (!o.shard.empty()) std::tie(settings.shard, settings.shards) = *parse_shard(o.shard);
  settings.stage = o.stage;
  settings.new_study = o.new_study;
  settings.sync = o.sync;
  settings.command = command;
  settings.compile = compile_options_of(o.limits);
  settings.confinement = confinement_of(o.limits);
  const bool show = !o.no_progress && (o.progress || ::isatty(STDERR_FILENO) == 1);
  ProgressLine line(show);
  const experiment::StudyRunOutcome outcome = experiment::run_study(
      study, settings, stop_requested,
      [&line](const experiment::StudyProgress& p) { show_progress(line, p); });
  line.end();

  const std::string shard = std::to_string(settings.shard) + "/" + std::to_string(settings.shards);
  std::cout << "study " << study.name << " in " << out.string() << ", shard " << shard << ": "
            << outcome.finished_now << " run(s) finished now, " << outcome.already_finished
            << " already finished, " << outcome.remaining << " not run\n";
  if (outcome.damaged != 0)
    std::cout << "  " << outcome.damaged
              << " run folder(s) left incomplete by a power loss were removed and run again\n";
  std::cout << "  " << outcome.wall_seconds << " s, of which " << outcome.persistence_seconds
            << " s writing run folders (summed over threads)\n";
  if (outcome.stopped) {
    const int signal_number = stop_signal.load();
    std::cerr << "rmdp run: interrupted by " << (signal_number == SIGTERM ? "SIGTERM" : "SIGINT")
              << "; the runs that finished are kept. Resume with the same command:\n  " << command
              << "\n";
    return signal_number == SIGTERM ? exit_terminated : exit_interrupted;
  }
  if (outcome.waiting != 0) {
    std::cerr << "rmdp run: " << outcome.waiting
              << " run(s) of this shard reuse runs of other shards that are not finished yet; "
                 "run the same command again when those shards are done:\n  "
              << command << "\n";
    return exit_waiting;
  }
  std::cout << "  report: rmdp report " << out.string() << "\n";
  return exit_ok;
}

int run_run(const RunCommandOptions& o) {
  // From the start, so that a signal while the file is read or the tasks compile still ends the
  // study the documented way (the runner sees the request before its first run).
  if (!o.slurm) install_stop_handlers();
  try {
    const std::string command = shell_words(command_line());
    require_shipped_or_existing("EXPERIMENT", o.experiment, ShippedKind::experiment);
    const experiment::Study study =
        experiment::read_experiment_file(o.experiment, overrides_of(o.set));
    const std::filesystem::path out = o.output.empty()
                                          ? std::filesystem::path("results") / study.name
                                          : std::filesystem::path(o.output);
    if (o.slurm) return write_slurm(o, study, out);
    return run_locally(o, study, out, command);
  } catch (const SettingsError& e) {
    // A stage the study does not have is a flag out of its range, as --shard 4/3 is: exit 2.
    if (e.setting() != "StudyRunSettings::stage") {
      report_run_error(o);
      return exit_error;
    }
    std::cerr << settings_message(e.setting(), e.problem()) << "\n";
    return exit_usage;
  } catch (...) {
    report_run_error(o);
    return exit_error;
  }
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "run", "Run a study written as an experiment file, every run persisted as it ends");
  app->add_option("EXPERIMENT", o->experiment, "The experiment file (TOML, docs/experiments.md)")
      ->required()
      ->check(non_empty_path());
  app->add_option("-o,--output", o->output, "The study's output folder (default results/<name>)")
      ->type_name("DIR")
      ->check(non_empty_path());
  add_removed_flag(*app, "--out", "-o/--output");
  app->add_option("-j,--jobs", o->jobs,
                  "Threads, at most " + std::to_string(max_jobs) +
                      "; results do not depend on it (default 1)")
      ->check(jobs_value());
  CLI::Option* shard =
      app->add_option("--shard", o->shard,
                      "Run shard I of N only (1 <= I <= N); the union of the N shards is the "
                      "whole study, byte for byte")
          ->type_name("I/N")
          ->check(shard_value());
  CLI::Option* stage = app->add_option("--stage", o->stage,
                                       "Run only the runs of this stage (0 = without transfer; "
                                       "as SLURM job arrays run them)")
                           ->check(count_in(0));
  app->add_option("--set", o->set,
                  "Change the experiment file as it is read: KEY a dotted path "
                  "(experiment.runs, algorithm.s2l.episodes), VALUE a TOML value; repeatable")
      ->type_name("KEY=VALUE")
      ->check(override_value());
  app->add_flag("--new-study", o->new_study,
                "Accept an output folder that holds another or a changed experiment: its "
                "study.json is replaced; run folders of unchanged runs are kept and reused");
  add_compile_limit_options(*app, o->limits);
  // A shipped experiment file may be named by its short name (shipped_data.hpp).
  app->get_option("EXPERIMENT")
      ->description(
          "The experiment file (TOML, docs/experiments.md), or the name of one shipped "
          "with rmdp (navigation)")
      ->transform(
          [](const std::string& file) { return resolve_shipped(file, ShippedKind::experiment); },
          "", "");
  app->add_flag("--sync", o->sync,
                "fsync every run folder as it is published, so that it survives a power loss "
                "(slower: about six fsyncs per run)");
  CLI::Option* slurm =
      app->add_flag("--slurm", o->slurm,
                    "Write the study as SLURM job arrays (DIR/slurm/stage<S>.sbatch, one array "
                    "per stage, one array task per shard) instead of running it")
          ->excludes(shard, stage);
  app->add_option("--shards", o->slurm_shards, "With --slurm: array tasks per stage (default 4)")
      ->check(count_in(1))
      ->needs(slurm);
  app->add_option("--slurm-option", o->slurm_options,
                  "With --slurm: one more #SBATCH option of every job script, e.g. "
                  "--slurm-option=--partition=long; repeatable")
      ->type_name("OPT")
      ->allow_extra_args(false)
      ->needs(slurm);
  app->add_flag("--submit", o->submit,
                "With --slurm: submit the job arrays with sbatch, each stage after the previous "
                "one succeeded")
      ->needs(slurm);
  CLI::Option* progress = app->add_flag("--progress", o->progress,
                                        "Show progress on stderr even when it is not a terminal");
  app->add_flag("--no-progress", o->no_progress, "Never show progress")->excludes(progress);
  app->footer(
      "Exit status: 0 when every run of the shard is done, 1 on an error, 2 on a bad command "
      "line, 3 when runs wait for other shards' runs, 130/143 when interrupted by "
      "SIGINT/SIGTERM (run the same command again to resume). See docs/experiments.md.");
  return {app, [o] { return run_run(*o); }};
}

}  // namespace rmdp::cli
