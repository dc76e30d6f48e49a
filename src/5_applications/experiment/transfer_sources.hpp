#pragma once
// Which runs a transfer takes its past policies from: the source part's grid point of each target
// grid point (the one with the target's values of the source's swept keys), and the source tasks
// of each target task (the same domain file; with `vary`, equal on every other task parameter).
// Internal to the experiment module.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment_description.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment::detail {

/// A grid point of a part: every parameter key with its value, keys in sorted order.
using GridPoint = std::vector<std::pair<std::string, const nlohmann::json*>>;

/// Every grid point of a part, the first key varying slowest.
std::vector<GridPoint> grid_points(const PartDescription& part);

/// The position in grid_points(source) of the grid point whose value of each of the source's
/// swept keys is the target's at `point`; fails at the transfer's `from`, naming both parts and
/// the key, when there is none.
std::size_t source_grid_point(const PartDescription& target, const GridPoint& point,
                              const PartDescription& source);

/// The same for the source part of another study: the swept values (RunSpec::swept) of the runs
/// of `source` in `other` that a target run at `point` takes.
Assignments other_source_grid_point(const PartDescription& target, const GridPoint& point,
                                    const StudyPart& source, const Study& other);

/// The source tasks of the target tasks of one transfer.
class SourceTasks {
 public:
  /// `candidates`: the tasks of the study holding the source part, `other` whether that is
  /// another study (whose task "the same as the target" is found by its parameters, not its
  /// index). Fails at a name of `vary` that no candidate of a target's domain file has.
  SourceTasks(const TransferDescription& t, const std::vector<StudyTask>& targets,
              const std::vector<StudyTask>& candidates, bool other);

  /// The source tasks of `task`, in the candidates' order (run number and id left to fill);
  /// fails when there is none.
  std::vector<SourceRun> of(const StudyTask& task) const;

 private:
  const std::filesystem::path& canonical(const std::filesystem::path& file) const;
  void check_vary(const std::vector<StudyTask>& targets) const;

  const TransferDescription& t_;
  const std::vector<StudyTask>& candidates_;
  bool other_;
  mutable std::map<std::filesystem::path, std::filesystem::path> canonical_;
};

}  // namespace rmdp::experiment::detail
