#pragma once
// What `rmdp learn` writes: the tidy per-episode CSV and the JSON summary (docs/cli.md).

#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/5_applications/experiment/experiment.hpp"

namespace rmdp::experiment {

/// Where an experiment came from, for the summary.
struct ExperimentContext {
  std::string tool_version;
  std::string domain_file;
  std::string domain;
  std::vector<std::pair<std::string, std::string>> task;  ///< every task parameter, effective value
  abstraction::AbstractionSettings abstraction;
  std::size_t num_states = 0;
  std::size_t num_abstract_states = 0;
  std::size_t num_abstract_actions = 0;
  /// The model's H, the episode cap when ExperimentSettings::max_steps is unset: the summary
  /// records the cap that applied.
  std::size_t horizon = 0;
  std::vector<std::string> past_policies;  ///< labels (files), in policy order 2..
};

/// The CSV columns, in order.
extern const char* const episodes_csv_header;

/// One row per run x episode, runs in order (docs/cli.md lists the columns). Reals are written in
/// their shortest round-trip form, so equal results give equal bytes; NaN (not evaluated) is an
/// empty field.
void write_episodes_csv(std::ostream& out, const ExperimentResult& result);

/// The summary: parameters, seed, version, context, totals, per-policy usage shares, V* and the
/// final values, wall time. Pretty-printed JSON.
std::string summary_json(const ExperimentResult& result, const ExperimentSettings& settings,
                         const ExperimentContext& context);

/// Checks, before an experiment starts, that write_results(dir, ...) can write there
/// (check_output_folder, and the two files if DIR exists: absent or regular files). Throws
/// rmdp::Error naming the path and the reason.
void check_results_folder(const std::filesystem::path& dir);

/// Writes DIR/episodes.csv and DIR/summary.json, creating DIR if needed, published together
/// (write_files_together) with summary.json as the commit record: a summary.json is only
/// ever next to the complete CSV of the same experiment; a run killed while publishing leaves
/// no summary.json. Throws rmdp::Error naming the path on failure.
void write_results(const std::filesystem::path& dir, const ExperimentResult& result,
                   const ExperimentSettings& settings, const ExperimentContext& context);

}  // namespace rmdp::experiment
