#pragma once
// summary.json of `rmdp report`: per group the runs, early and final means with their 95% CI,
// V*, the final values and S2L-RL's policy usage; the missing runs; the transfer matrices.

#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/statistics.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

namespace rmdp::experiment {

/// The episodes the early and the final means are taken over, for runs of `episodes` episodes:
/// the first and the last tenth, at least one.
std::size_t summary_span(std::size_t episodes);

/// The estimate over runs of each run's mean of field over episodes [from, to) (clipped to the
/// run's episodes; a run without any is left out). `from_end`: the last `count` episodes.
Estimate per_run_mean(const RunGroup& group, double (*field)(const agents::EpisodeStatistics&),
                      std::size_t count, bool from_end);

/// The summary, pretty-printed (dump(2)) with a final newline.
std::string report_summary_json(const StoredStudy& study, const std::vector<RunGroup>& groups,
                                const std::vector<TransferMatrix>& matrices,
                                const std::vector<std::size_t>& windows);

}  // namespace rmdp::experiment
