#pragma once
// An experiment file as read and checked, every default filled in, before it is expanded into
// runs: the middle stage of read_experiment_file. Internal to the experiment module.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment::detail {

/// The most runs (and tasks) a study may have: a typo such as runs = 100000000 is an error, not
/// an attempt to hold 10^8 run descriptions in memory.
inline constexpr std::size_t max_study_runs = 1'000'000;

/// Where a value was written, so that problems found after reading (transfer, cycles) can name
/// it. An override's value has override_number > 0 and override_key its key as given;
/// override_target is the key it sets, spelt as `key` is ("algorithm[1].epsilon").
struct Place {
  std::shared_ptr<const std::filesystem::path> file;
  std::size_t line = 0;
  std::size_t column = 0;
  std::string key;
  std::size_t override_number = 0;
  std::string override_key;
  std::string override_target;
};

/// Throws the ExperimentFileError of `problem` at `place`.
[[noreturn]] void fail(const Place& place, const std::string& problem);

/// A part parameter's values: one (not swept), or the grid's values in the order written.
struct ParameterValues {
  std::vector<nlohmann::json> values;
  std::vector<Place> places;  ///< of each value; empty for a built-in default
  bool swept() const { return values.size() > 1; }
};

struct DomainDescription {
  std::string file_as_given;
  std::filesystem::path file;  ///< resolved against the experiment file's folder
  std::string sha256;
  std::vector<Assignments> tasks;  ///< every task of the grid(s), in order
  Place place;                     ///< of the entry's `file`
};

struct TransferDescription {
  std::string from;
  bool include_own_task = false;
  std::string experiment_as_given;  ///< empty: this file
  std::string results_as_given;
  std::filesystem::path experiment;  ///< resolved against the experiment file's folder
  std::filesystem::path results;
  /// Task parameters a source task may differ in from the target (`vary`); empty: every one.
  std::vector<std::string> vary;
  Place place;  ///< of the `transfer` table
  Place from_place;
  Place experiment_place;
  Place vary_place;                ///< of the `vary` array
  std::vector<Place> vary_places;  ///< of each name in `vary`
};

struct PartDescription {
  std::string name;
  Algorithm algorithm = Algorithm::s2l;
  Place place;  ///< of the entry's `name`
  /// Every sweepable key (learner, schedule, abstraction, seed_stream) with its values, defaults
  /// filled in; a `null` value stands for "the task's" (discount, max_steps) or "every type"
  /// (abstracted_types).
  std::map<std::string, ParameterValues> parameters;
  bool save_abstract_policy = false;
  bool save_q = false;
  std::optional<TransferDescription> transfer;
  std::vector<std::string> swept() const;
};

struct ExperimentDescription {
  std::filesystem::path file;
  std::string name;
  std::uint64_t seed = 1;
  std::size_t runs = 1;
  Place runs_place;
  nlohmann::json episodes;   ///< [experiment]'s, or null
  nlohmann::json max_steps;  ///< [experiment]'s, or null
  /// [defaults] as written (each value checked), so that a changed default is named as such.
  nlohmann::json defaults = nlohmann::json::object();
  std::vector<DomainDescription> domains;
  std::vector<PartDescription> parts;
};

}  // namespace rmdp::experiment::detail
