#include "rmdp/5_applications/experiment/experiment_file.hpp"

#include <algorithm>
#include <map>
#include <system_error>
#include <utility>

#include "experiment_reading.hpp"
#include "overrides.hpp"
#include "study_expansion.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment {
namespace {

namespace fs = std::filesystem;

std::string file_message(const fs::path& file, std::size_t line, std::size_t column,
                         const std::string& key, const std::string& problem) {
  std::string text = file.string();
  if (line != 0) text += ":" + std::to_string(line) + ":" + std::to_string(column);
  text += ": ";
  if (!key.empty()) text += key + ": ";
  return text + problem;
}

fs::path canonical_or_same(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  return error ? path : canonical;
}

/// Reads experiment files, those that transfers name in turn, each once; a file that names one
/// still being read is a cycle.
class StudyReader {
 public:
  Study read(const fs::path& file, const std::vector<ExperimentOverride>& overrides) {
    reading_.push_back(canonical_or_same(file));
    toml::table root = detail::parse_toml_file(file);
    detail::TomlPlaces places(file);
    detail::apply_overrides(root, overrides, places);
    detail::ExperimentDescription d = detail::read_description(file, root, places);
    Study study = detail::expand_study(
        std::move(d),
        [this](const detail::TransferDescription& t) -> const Study& { return other(t); });
    reading_.pop_back();
    return study;
  }

 private:
  const Study& other(const detail::TransferDescription& t) {
    const fs::path canonical = canonical_or_same(t.experiment);
    const auto on_stack = std::find(reading_.begin(), reading_.end(), canonical);
    if (on_stack != reading_.end()) {
      std::string cycle;
      for (auto it = on_stack; it != reading_.end(); ++it) cycle += it->string() + " -> ";
      detail::fail(t.experiment_place,
                   "experiment files transfer in a cycle: " + cycle + canonical.string());
    }
    if (const auto found = read_.find(canonical); found != read_.end()) return found->second;
    std::error_code error;
    if (!fs::is_regular_file(t.experiment, error))
      detail::fail(t.experiment_place, "no such experiment file: " + t.experiment.string());
    Study study = read(t.experiment, {});
    return read_.emplace(canonical, std::move(study)).first->second;
  }

  std::vector<fs::path> reading_;
  std::map<fs::path, Study> read_;
};

}  // namespace

ExperimentFileError::ExperimentFileError(fs::path file, std::size_t line, std::size_t column,
                                         std::string key, const std::string& problem)
    : Error(file_message(file, line, column, key, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

ExperimentFileError::ExperimentFileError(fs::path file, std::size_t override_number,
                                         std::string override_key, const std::string& problem)
    : Error(file.string() + ": override " + std::to_string(override_number) + " (" + override_key +
            "): " + problem),
      file_(std::move(file)),
      key_(std::move(override_key)),
      override_number_(override_number) {}

Study read_experiment_file(const fs::path& file, const std::vector<ExperimentOverride>& overrides) {
  return StudyReader().read(file, overrides);
}

}  // namespace rmdp::experiment
