#pragma once
// Experiment files (TOML): a study's domains, task grids, algorithms with parameter grids, runs,
// episodes, horizon, seed and transfer sources (docs/experiments.md, "The experiment file").

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// A bad experiment file: `file:line:col: key: problem`, where `key` is the dotted path of the
/// offending key ("algorithm[2].epsilon", "domain[0].tasks.goal"). A bad override (below) is
/// `file: override N (KEY): problem`, N counted from 1, KEY the override's key as given, with
/// line() and column() 0.
class ExperimentFileError : public Error {
 public:
  ExperimentFileError(std::filesystem::path file, std::size_t line, std::size_t column,
                      std::string key, const std::string& problem);
  /// An error in override number `override_number` (from 1) of read_experiment_file.
  ExperimentFileError(std::filesystem::path file, std::size_t override_number,
                      std::string override_key, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& key() const { return key_; }
  /// 0 when the error is in the file; else the number (from 1) of the offending override.
  std::size_t override_number() const { return override_number_; }

 private:
  std::filesystem::path file_;
  std::size_t line_ = 0;
  std::size_t column_ = 0;
  std::string key_;
  std::size_t override_number_ = 0;
};

/// One change to the experiment file made when it is read: `key` a dotted path into the file
/// ("experiment.runs", "defaults.epsilon", "algorithm.s2l.episodes" naming the entry by its name,
/// "domain.0.tasks" naming it by its position), `value` a TOML value ("8", "[0.1, 0.2]",
/// "\"variant\""). The key is set, or added when the file does not have it.
struct ExperimentOverride {
  std::string key;
  std::string value;
};

/// Reads `file` and expands it into its runs (every grid point x task x run number), resolving
/// transfer references (to parts of this file or of other experiment files, read in turn; a
/// cycle is an error). Domain files are hashed, not compiled. The overrides are applied in order
/// before anything is checked, and are part of the resolved experiment; experiment files read for
/// transfer are read without them. Throws ExperimentFileError.
Study read_experiment_file(const std::filesystem::path& file,
                           const std::vector<ExperimentOverride>& overrides = {});

/// The first difference between two resolved experiments (Study::resolved_json), as
/// `key: was OLD, now NEW` (or `key: added` / `key: removed`); nullopt when they are equal. The
/// `experiment` and `defaults` tables are compared first: a key written there is named, not the
/// entries' resolved keys it sets.
std::optional<std::string> first_difference(const std::string& old_resolved,
                                            const std::string& new_resolved);

}  // namespace rmdp::experiment
