#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

#include <algorithm>
#include <ostream>
#include <tuple>
#include <utility>

#include "rmdp/5_applications/experiment/tidy_csv.hpp"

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
  for (std::vector<bool>& row : m.has_source) row.push_back(false);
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

// Keeps only the columns some target had as a source (reuse from another study needs none of
// this study's tasks), this study's tasks first, then other studies' by folder and task, so that
// the columns do not depend on which policy a run happened to follow first.
void tidy_sources(TransferMatrix& m) {
  std::vector<std::size_t> keep;
  for (std::size_t s = 0; s < m.sources.size(); ++s)
    if (std::any_of(m.has_source.begin(), m.has_source.end(),
                    [&](const std::vector<bool>& row) { return row[s]; }))
      keep.push_back(s);
  std::stable_sort(keep.begin(), keep.end(), [&](std::size_t a, std::size_t b) {
    const TransferMatrix::Source &x = m.sources[a], &y = m.sources[b];
    return std::make_tuple(!x.results.empty(), x.results, x.task) <
           std::make_tuple(!y.results.empty(), y.results, y.task);
  });
  TransferMatrix tidy = m;
  tidy.sources.clear();
  for (std::size_t s : keep) tidy.sources.push_back(m.sources[s]);
  for (std::size_t t = 0; t < m.targets.size(); ++t) {
    tidy.share[t].clear();
    tidy.has_source[t].clear();
    for (std::size_t s : keep) {
      tidy.share[t].push_back(m.share[t][s]);
      tidy.has_source[t].push_back(m.has_source[t][s]);
    }
  }
  m = std::move(tidy);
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
    m.has_source.emplace_back(m.sources.size(), false);
    std::size_t episodes = 0;
    for (const StoredRun* run : group.runs) {
      for (const SourceRun& source : run->sources)
        m.has_source.back()[source_index(m, study, source)] = true;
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
  for (TransferMatrix& m : out) tidy_sources(m);
  return out;
}

void write_transfer_csv(std::ostream& out, const StoredStudy& study,
                        const std::vector<TransferMatrix>& matrices) {
  const std::vector<std::string> swept_names = swept_parameter_names(study);
  out << "part";
  for (const std::string& name : swept_names) out << ',' << csv_field("param." + name);
  out << ",target,source,source_results,source_label,episodes,share\n";
  for (const TransferMatrix& m : matrices) {
    std::string prefix = csv_field(m.part->name);
    for (const std::string& name : swept_names) {
      prefix += ',';
      for (const auto& [key, value] : m.swept)
        if (key == name) prefix += csv_field(value);
    }
    for (std::size_t t = 0; t < m.targets.size(); ++t)
      for (std::size_t s = 0; s < m.sources.size(); ++s) {
        const TransferMatrix::Source& source = m.sources[s];
        out << prefix << ',' << m.targets[t] << ',' << source.task << ','
            << csv_field(source.results.string()) << ',' << csv_field(source.label) << ','
            << m.episodes[t] << ',' << (m.has_source[t][s] ? csv_number(m.share[t][s]) : "")
            << '\n';
      }
  }
}

}  // namespace rmdp::experiment
