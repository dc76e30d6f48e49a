#pragma once
// Running a study: every run persists on its own, finished runs are skipped, shards split the
// runs, a stop request ends the study without a half-written file (docs/experiments.md).

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// How a study is run. Shards are numbered 1..shards.
struct StudyRunSettings {
  std::filesystem::path out;  ///< the study's output folder
  std::size_t jobs = 1;       ///< threads; results do not depend on it
  std::size_t shard = 1;
  std::size_t shards = 1;
  std::optional<std::size_t> stage;  ///< only this stage's runs (as SLURM job arrays run them)
  bool new_study = false;  ///< accept an output folder holding another or a changed experiment
  /// fsync every file and folder of a run as it is published, so that it survives a power loss
  /// (about six fsyncs per run). Without it a run folder is still whole whenever the process
  /// dies; one that a power loss damaged is run again on resume.
  bool sync = false;
  std::string command;  ///< the command line, recorded with every run
  /// Limits of each task's compilation (Prolog time per query, states, memory estimate). The
  /// domain files are untrusted code: each task is loaded and compiled in a confined child
  /// process (domain::compile_file_confined) under `confinement`'s limits.
  domain::CompileOptions compile;
  domain::ConfinedCompileSettings confinement;
};

struct StudyProgress {
  std::size_t runs_done = 0;   ///< finished by this call
  std::size_t runs_total = 0;  ///< to run by this call (the shard's unfinished runs)
  double elapsed_seconds = 0.0;
};
using StudyProgressCallback = std::function<void(const StudyProgress&)>;

struct StudyRunOutcome {
  std::size_t finished_now = 0;
  std::size_t already_finished = 0;  ///< skipped: their folders were there
  std::size_t remaining = 0;         ///< not run: stopped, or waiting for source runs
  std::size_t waiting = 0;           ///< of those, waiting for source runs of other shards
  bool stopped = false;              ///< a stop was requested
  double wall_seconds = 0.0;
  double persistence_seconds = 0.0;  ///< summed over threads: making and writing run folders
  std::size_t damaged = 0;  ///< run folders a power loss left incomplete, removed and run again
};

/// The indices into study.runs of shard `shard` of `shards` (of `stage` only, when given): a
/// deterministic part that depends on the study alone; the shards' union is every run.
std::vector<std::size_t> shard_runs(const Study& study, std::size_t shard, std::size_t shards,
                                    std::optional<std::size_t> stage = std::nullopt);

/// Runs the unfinished runs of the shard into settings.out, each published atomically as
/// out/runs/<id>/ when it ends. `stop` is polled between episodes: once true no run starts and
/// running ones are abandoned without output. Throws SettingsError for bad settings
/// ("StudyRunSettings::shard ..."), rmdp::Error naming the folder when it holds another or a
/// changed experiment (with the field that changed) or cannot be written.
StudyRunOutcome run_study(const Study& study, const StudyRunSettings& settings,
                          const std::atomic<bool>& stop,
                          const StudyProgressCallback& progress = {});

}  // namespace rmdp::experiment
