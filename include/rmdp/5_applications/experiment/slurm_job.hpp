#pragma once
// A study as SLURM job arrays: one array per stage, one array task per shard, each stage after
// the previous one has succeeded (docs/experiments.md, "SLURM").

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace rmdp::experiment {

struct SlurmJobSettings {
  std::filesystem::path rmdp;               ///< the rmdp executable the array tasks run (absolute)
  std::filesystem::path experiment_file;    ///< absolute
  std::filesystem::path out;                ///< the study's output folder (absolute, shared)
  std::size_t shards = 1;                   ///< array tasks per stage
  std::size_t stages = 1;                   ///< Study::num_stages()
  std::size_t jobs = 1;                     ///< threads per array task (--cpus-per-task)
  std::vector<std::string> sbatch_options;  ///< extra `#SBATCH` options, e.g. "--partition=debug"
  /// More arguments of every array task's `rmdp run`, after the others: the overrides the study
  /// was read with ("--set", "experiment.runs=8"), without which the tasks would read another
  /// study.
  std::vector<std::string> run_arguments;
};

/// Writes out/slurm/stage<k>.sbatch for every stage and returns them in stage order. Each array
/// task k runs `rmdp run EXPERIMENT --output OUT --shard k/N --stage s --jobs J RUN_ARGUMENTS...`;
/// logs go to out/slurm/. Throws SettingsError ("SlurmJobSettings::shards must be at least 1") or
/// rmdp::Error naming a file that cannot be written.
std::vector<std::filesystem::path> write_slurm_scripts(const SlurmJobSettings& settings);

/// Submits the scripts with `sbatch --parsable`, each after the previous one succeeded
/// (--dependency=afterok:<id>); returns the job ids. Throws rmdp::Error when sbatch cannot be
/// run ("sbatch not found on PATH") or refuses a script (with its message).
std::vector<std::string> submit_slurm_scripts(const std::vector<std::filesystem::path>& scripts,
                                              const std::string& sbatch = "sbatch");

}  // namespace rmdp::experiment
