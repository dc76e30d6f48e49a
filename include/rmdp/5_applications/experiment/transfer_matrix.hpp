#pragma once
// Which past policies S2L-RL with reuse followed: per target task and source task, the share of
// the target's episodes in which the past policy learned on that source was chosen.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/report_groups.hpp"

namespace rmdp::experiment {

struct TransferMatrix {
  const StudyPart* part = nullptr;
  std::size_t point = 0;  ///< the part's grid point (RunGroup::point)
  Assignments swept;
  std::vector<std::size_t> targets;  ///< task indices of this study, in study order
  /// A source task: of this study (results empty) or of another study's output folder.
  struct Source {
    std::filesystem::path results;
    std::size_t task = 0;
    std::string label;  ///< task_label of this study's task; "RESULTS task N" for another's
  };
  std::vector<Source> sources;  ///< this study's tasks in study order, then others as first met
  std::vector<std::size_t> episodes;       ///< per target: episodes of its runs
  std::vector<std::vector<double>> share;  ///< targets x sources
};

/// One matrix per grid point of every part with transfer that has finished runs, built from the
/// per-task groups. A run's past policy j (EpisodeStatistics::past_index) is its sources[j].
std::vector<TransferMatrix> transfer_matrices(const StoredStudy& study,
                                              const std::vector<RunGroup>& groups);

}  // namespace rmdp::experiment
