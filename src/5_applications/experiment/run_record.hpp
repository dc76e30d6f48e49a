#pragma once
// The files of a run folder other than the learner's own (episodes.csv, abstract_policy.json):
// run.json, q.csv and provenance.json (docs/experiments.md, "The output folder").

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// What the runner learned about a run's task while preparing it.
struct RunTaskFacts {
  std::string domain;  ///< the domain's name
  std::size_t num_states = 0;
  std::size_t num_abstract_states = 0;
  std::size_t num_abstract_actions = 0;
  std::optional<double> optimal_value;  ///< V*, when the run is evaluated
};

/// The run's record: identity, task, seed (as digits), effective settings, sources, version,
/// results and the files beside it. Deterministic: equal runs give equal bytes.
std::string run_json(const Study& study, const RunSpec& run, const ExperimentSettings& effective,
                     const RunTaskFacts& facts, const RunResult& result,
                     const std::vector<std::string>& files);

/// The final concrete Q: header "state,<action name>...", one row per state (RFC 4180 quoting).
std::string q_csv(const model::TabularRmdp& model, const learn::QFunction& q);

/// What is not a function of the experiment: command, date (UTC, ISO 8601), host, shard, threads,
/// the run's wall time, and where the experiment file was (as given and the working directory it
/// is relative to), which study.json and run.json leave out so that they are the same everywhere.
std::string provenance_json(const std::string& command, std::size_t shard, std::size_t shards,
                            std::size_t jobs, double wall_seconds,
                            const std::filesystem::path& experiment_file);

}  // namespace rmdp::experiment
