#include "rmdp/5_applications/experiment/report_summary.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "record_formats.hpp"

namespace rmdp::experiment {

namespace {

using Json = nlohmann::ordered_json;

Json number(double v) {
  return std::isnan(v) ? Json(nullptr) : Json(v);
}

Json estimate_json(const Estimate& e) {
  return {{"n", e.n}, {"mean", number(e.mean)}, {"sd", number(e.sd)}, {"ci95", number(e.ci95)}};
}

Json assignments_json(const Assignments& assignments) {
  Json j = Json::object();
  for (const auto& [key, value] : assignments) j[key] = value;
  return j;
}

double discounted(const agents::EpisodeStatistics& e) {
  return e.discounted_return;
}
double total(const agents::EpisodeStatistics& e) {
  return e.total_reward;
}
double goal(const agents::EpisodeStatistics& e) {
  return e.goal_reached ? 1.0 : 0.0;
}
double steps(const agents::EpisodeStatistics& e) {
  return static_cast<double>(e.steps);
}

// Each run's last evaluated value of `field`, as an estimate over the runs that have one.
Estimate final_value(const RunGroup& group, double agents::EpisodeStatistics::*field) {
  std::vector<double> last;
  for (const StoredRun* run : group.runs)
    for (auto it = run->episodes.rbegin(); it != run->episodes.rend(); ++it)
      if (!std::isnan((*it).*field)) {
        last.push_back((*it).*field);
        break;
      }
  return estimate(last);
}

// Shares of the episodes (of the first `count` of every run, or all) that followed each policy.
Json usage_json(const RunGroup& group, std::size_t count) {
  double concrete = 0, abstract = 0, past = 0, episodes = 0;
  for (const StoredRun* run : group.runs)
    for (std::size_t k = 0; k < std::min(count, run->episodes.size()); ++k) {
      const agents::PolicyKind p = run->episodes[k].policy;
      concrete += p == agents::PolicyKind::concrete;
      abstract += p == agents::PolicyKind::abstract;
      past += p == agents::PolicyKind::past;
      ++episodes;
    }
  if (episodes == 0) episodes = 1;
  return {{"concrete", concrete / episodes},
          {"abstract", abstract / episodes},
          {"past", past / episodes}};
}

Json group_json(const StoredStudy& study, const RunGroup& g) {
  std::size_t episodes = 0;
  for (const StoredRun* run : g.runs) episodes = std::max(episodes, run->episodes.size());
  const std::size_t span = summary_span(episodes);
  Json j;
  j["domain"] = g.domain;
  j["task"] = g.task ? Json(*g.task) : Json("all");
  j["parameters"] = g.task ? assignments_json(study.tasks[*g.task].parameters) : Json(nullptr);
  j["part"] = g.part->name;
  j["algorithm"] = to_string(g.part->algorithm);
  j["swept"] = assignments_json(g.swept);
  j["runs"] = g.runs.size();
  j["episodes"] = episodes;
  j["early_episodes"] = span;
  j["final_episodes"] = span;
  const std::pair<const char*, double (*)(const agents::EpisodeStatistics&)> measures[] = {
      {"discounted_return", discounted}, {"return", total}, {"goal", goal}, {"steps", steps}};
  for (const auto& [name, field] : measures)
    j[name] = {{"early", estimate_json(per_run_mean(g, field, span, false))},
               {"final", estimate_json(per_run_mean(g, field, span, true))}};
  std::vector<double> optimal;
  for (const StoredRun* run : g.runs)
    if (run->optimal_value) optimal.push_back(*run->optimal_value);
  // V* of one task is the same in every run; over a domain's tasks, their mean.
  j["optimal_value"] = optimal.empty() ? Json(nullptr) : number(estimate(optimal).mean);
  const Estimate concrete = final_value(g, &agents::EpisodeStatistics::concrete_value);
  const Estimate abstract = final_value(g, &agents::EpisodeStatistics::abstract_value);
  j["final_concrete_value"] = concrete.n ? estimate_json(concrete) : Json(nullptr);
  j["final_abstract_value"] = abstract.n ? estimate_json(abstract) : Json(nullptr);
  if (g.part->algorithm == Algorithm::s2l)
    j["policy_usage"] = {{"all", usage_json(g, episodes)}, {"early", usage_json(g, span)}};
  return j;
}

Json matrix_json(const TransferMatrix& m) {
  Json sources = Json::array();
  for (const TransferMatrix::Source& s : m.sources)
    sources.push_back({{"task", s.task},
                       {"results", s.results.empty() ? Json(nullptr) : Json(s.results.string())},
                       {"label", s.label}});
  // A cell with no source (the target's own task under leave-one-out) is null, not a share of 0.
  Json share = Json::array();
  for (std::size_t t = 0; t < m.share.size(); ++t) {
    Json row = Json::array();
    for (std::size_t s = 0; s < m.share[t].size(); ++s)
      row.push_back(m.has_source[t][s] ? Json(m.share[t][s]) : Json(nullptr));
    share.push_back(row);
  }
  return {{"part", m.part->name},   {"swept", assignments_json(m.swept)},
          {"targets", m.targets},   {"sources", sources},
          {"episodes", m.episodes}, {"share", share}};
}

}  // namespace

std::size_t summary_span(std::size_t episodes) {
  return std::max<std::size_t>(1, episodes / 10);
}

Estimate per_run_mean(const RunGroup& group, double (*field)(const agents::EpisodeStatistics&),
                      std::size_t count, bool from_end) {
  std::vector<double> means;
  for (const StoredRun* run : group.runs) {
    const std::size_t n = run->episodes.size(), used = std::min(count, n);
    if (used == 0) continue;
    const std::size_t from = from_end ? n - used : 0;
    double sum = 0.0;
    for (std::size_t k = from; k < from + used; ++k) sum += field(run->episodes[k]);
    means.push_back(sum / static_cast<double>(used));
  }
  return estimate(means);
}

std::string report_summary_json(const StoredStudy& study, const std::vector<RunGroup>& groups,
                                const std::vector<TransferMatrix>& matrices,
                                const std::vector<std::size_t>& windows) {
  Json j;
  j["format"] = report_format.name;
  j["format_version"] = report_format.version;
  j["study"] = study.name;
  j["confidence_interval"] =
      "95% CI of the mean over runs: mean +/- t(0.975, n-1) * sd / sqrt(n), Student's t with "
      "n-1 degrees of freedom, sd the sample standard deviation (n-1 denominator); runs are "
      "independent";
  j["windows"] = windows;
  const std::size_t expected = study.runs.size() + study.missing.size();
  j["runs"] = {{"expected", expected},
               {"finished", study.runs.size()},
               {"missing", study.missing.size()},
               {"ignored_folders", study.ignored_folders}};
  Json missing = Json::array();
  for (const StoredStudy::Missing& m : study.missing)
    missing.push_back({{"id", m.id}, {"part", m.part}, {"task", m.task}, {"run", m.run}});
  j["missing"] = missing;
  Json out_groups = Json::array();
  for (const RunGroup& g : groups) out_groups.push_back(group_json(study, g));
  j["groups"] = out_groups;
  Json out_matrices = Json::array();
  for (const TransferMatrix& m : matrices) out_matrices.push_back(matrix_json(m));
  j["transfer"] = out_matrices;
  return j.dump(2) + "\n";
}

}  // namespace rmdp::experiment
