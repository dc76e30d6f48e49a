#pragma once
// A study: an experiment file expanded into its runs, every run fully resolved
// (docs/experiments.md).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"

namespace rmdp::experiment {

/// Parameter assignments in key order, values as written in the file (numbers in their shortest
/// round-trip form).
using Assignments = std::vector<std::pair<std::string, std::string>>;

/// One task of a study: a domain file and its task parameters.
struct StudyTask {
  std::size_t index = 0;              ///< position in Study::tasks (the task's seed stream)
  std::filesystem::path domain_file;  ///< resolved against the experiment file's folder
  std::string domain_sha256;          ///< of the domain file's bytes, lowercase hex
  Assignments parameters;
  /// As the experiment file writes it (relative to the file's folder): what study.json and
  /// run.json record, so that they do not depend on the folder `rmdp run` is started in. A
  /// stored study's `domain_file` is this path too (the experiment file's folder is unknown).
  std::string domain_file_as_written;
};

/// Where a run's past policies come from (S2L-RL with reuse): the final Q_ab of runs of another
/// part with the same run number, at the grid point whose swept values are the target's.
struct TransferSource {
  std::string part;                  ///< the source part's name
  std::filesystem::path experiment;  ///< empty: this study; else another experiment file
  std::filesystem::path results;     ///< that experiment's output folder (when `experiment` is set)
  bool include_own_task = false;     ///< tasks = "all"; false: "others" (leave-one-out)
  std::string experiment_as_written;  ///< `experiment` as the file writes it: what is recorded
  std::string results_as_written;     ///< `results` as the file writes it: what is recorded
  /// The task parameters in which a source task may differ from the target (`vary`): the
  /// sources are the tasks equal to the target on every other parameter. Empty: every task of
  /// the target's domain file.
  std::vector<std::string> vary;
};

/// A source run of a transfer, as the target run's settings record it.
struct SourceRun {
  std::string id;
  std::size_t task = 0;  ///< index into the source study's tasks
  std::size_t run = 0;
  std::filesystem::path results;   ///< the output folder holding it; empty: the target's own
  std::string results_as_written;  ///< `results` as the experiment file writes it: recorded
};

/// One run, fully resolved: everything that determines its results.
struct RunSpec {
  std::string id;    ///< hash of resolved_settings_json(study, run): the run's identity
  std::string part;  ///< the algorithm entry's name
  std::size_t task = 0;
  std::size_t run = 0;  ///< run number r, 0 <= r < runs
  /// algorithm, parameters, episodes, max_steps, eval_every, and seed = derive_seed(study seed,
  /// seed_stream + task), so that run r's seed is derive_seed(settings.seed, r) (run_one);
  /// runs = 1 and first_run = run, so that run_experiment with these settings is this run alone.
  /// `discount_from_task` says the discount is the task model's, set when the task is compiled.
  ExperimentSettings settings;
  bool discount_from_task = true;
  abstraction::AbstractionSettings abstraction;
  Assignments swept;  ///< the part's swept parameters and their values at this grid point
  std::optional<TransferSource> transfer;
  std::vector<SourceRun> sources;  ///< in past-policy order
  bool save_abstract_policy = false;
  bool save_q = false;
  std::size_t stage = 0;  ///< 0 without transfer; else 1 + the highest stage of its sources
  std::uint64_t seed() const { return derive_seed(settings.seed, run); }
};

/// One algorithm entry of the experiment file, as the report labels it.
struct StudyPart {
  std::string name;
  Algorithm algorithm = Algorithm::s2l;
  std::vector<std::string> swept;  ///< names of the parameters with more than one value
  std::optional<TransferSource> transfer;
};

struct Study {
  std::string name;
  std::filesystem::path file;  ///< the experiment file
  std::uint64_t seed = 1;
  std::vector<StudyTask> tasks;
  std::vector<StudyPart> parts;
  /// Every run, ordered by stage, part (as declared), grid point, task, run number.
  std::vector<RunSpec> runs;
  /// The experiment as read, every default filled in, as canonical JSON: a changed file on
  /// resume is found by comparing this.
  std::string resolved_json;
  std::size_t num_stages() const;
};

/// The canonical JSON (sorted keys, no spaces) of what determines a run's results: the domain
/// file's hash (not its path), task parameters, part, algorithm, every learner and abstraction
/// setting, episodes, horizon, evaluation schedule, seed, run number, and the source runs' ids.
std::string resolved_settings_json(const Study& study, const RunSpec& run);

}  // namespace rmdp::experiment
