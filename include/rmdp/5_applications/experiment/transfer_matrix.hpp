#pragma once
// Which past policies S2L-RL with reuse followed: per target task and source task, the share of
// the target's episodes in which the past policy learned on that source was chosen.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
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
  /// The tasks some target had as a source: this study's in study order, then other studies' by
  /// folder and task.
  std::vector<Source> sources;
  std::vector<std::size_t> episodes;       ///< per target: episodes of its runs
  std::vector<std::vector<double>> share;  ///< targets x sources
  /// targets x sources: whether any run of the target had the past policy of that source. A cell
  /// without one (a target's own task under leave-one-out reuse) has no share at all, which must
  /// not read as a measured 0; its `share` is 0.
  std::vector<std::vector<bool>> has_source;
};

/// One matrix per grid point of every part with transfer that has finished runs, built from the
/// per-task groups. A run's past policy j (EpisodeStatistics::past_index) is its sources[j].
std::vector<TransferMatrix> transfer_matrices(const StoredStudy& study,
                                              const std::vector<RunGroup>& groups);

/// transfer.csv: "part,param.<swept>...,target,source,source_results,source_label,episodes,share",
/// one row per matrix x target x source; `share` is empty where the target had no policy of that
/// source (its own task under leave-one-out), which is not a measured 0.
void write_transfer_csv(std::ostream& out, const StoredStudy& study,
                        const std::vector<TransferMatrix>& matrices);

}  // namespace rmdp::experiment
