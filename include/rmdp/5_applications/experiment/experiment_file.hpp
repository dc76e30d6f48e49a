#pragma once
// Experiment files (TOML): a study's domains, task grids, algorithms with parameter grids, runs,
// episodes, horizon, seed and transfer sources (docs/experiments.md, "The experiment file").

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// A bad experiment file: `file:line:col: key: problem`, where `key` is the dotted path of the
/// offending key ("algorithm[2].epsilon", "domain[0].tasks.goal").
class ExperimentFileError : public Error {
 public:
  ExperimentFileError(std::filesystem::path file, std::size_t line, std::size_t column,
                      std::string key, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& key() const { return key_; }

 private:
  std::filesystem::path file_;
  std::size_t line_;
  std::size_t column_;
  std::string key_;
};

/// Reads `file` and expands it into its runs (every grid point x task x run number), resolving
/// transfer references (to parts of this file or of other experiment files, read in turn; a
/// cycle is an error). Domain files are hashed, not compiled. Throws ExperimentFileError.
Study read_experiment_file(const std::filesystem::path& file);

/// The first difference between two resolved experiments (Study::resolved_json), as
/// `key: was OLD, now NEW` (or `key: added` / `key: removed`); nullopt when they are equal.
std::optional<std::string> first_difference(const std::string& old_resolved,
                                            const std::string& new_resolved);

}  // namespace rmdp::experiment
