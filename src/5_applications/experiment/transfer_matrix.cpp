#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

#include <algorithm>

namespace rmdp::experiment {

namespace {

std::size_t source_index(TransferMatrix& m, const StoredStudy& study, const SourceRun& source) {
  for (std::size_t i = 0; i < m.sources.size(); ++i)
    if (m.sources[i].results == source.results && m.sources[i].task == source.task) return i;
  const std::string label = source.results.empty() && source.task < study.tasks.size()
                                ? task_label(study.tasks[source.task])
                                : source.results.string() + " task " + std::to_string(source.task);
  m.sources.push_back({source.results, source.task, label});
  for (std::vector<double>& row : m.share) row.push_back(0.0);
  return m.sources.size() - 1;
}

TransferMatrix empty_matrix(const StoredStudy& study, const RunGroup& group) {
  TransferMatrix m;
  m.part = group.part;
  m.point = group.point;
  m.swept = group.swept;
  // This study's tasks come first, in study order, so matrices of leave-one-out reuse are square.
  for (const StudyTask& task : study.tasks) m.sources.push_back({{}, task.index, task_label(task)});
  return m;
}

}  // namespace

std::vector<TransferMatrix> transfer_matrices(const StoredStudy& study,
                                              const std::vector<RunGroup>& groups) {
  std::vector<TransferMatrix> out;
  for (const RunGroup& group : groups) {
    if (!group.task || !group.part->transfer) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const TransferMatrix& m) {
      return m.part == group.part && m.point == group.point;
    });
    if (it == out.end()) {
      out.push_back(empty_matrix(study, group));
      it = out.end() - 1;
    }
    TransferMatrix& m = *it;
    m.targets.push_back(*group.task);
    m.share.emplace_back(m.sources.size(), 0.0);
    std::size_t episodes = 0;
    for (const StoredRun* run : group.runs) {
      for (const agents::EpisodeStatistics& e : run->episodes) {
        ++episodes;
        if (e.policy != agents::PolicyKind::past || e.past_index >= run->sources.size()) continue;
        const std::size_t s = source_index(m, study, run->sources[e.past_index]);
        m.share.back()[s] += 1.0;
      }
    }
    m.episodes.push_back(episodes);
    if (episodes > 0)
      for (double& share : m.share.back()) share /= static_cast<double>(episodes);
  }
  return out;
}

}  // namespace rmdp::experiment
