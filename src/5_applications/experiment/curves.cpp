#include "rmdp/5_applications/experiment/curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>
#include <set>

#include "rmdp/5_applications/experiment/tidy_csv.hpp"

namespace rmdp::experiment {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr Measure all_measures[] = {
    Measure::discounted_return,
    Measure::total_return,
    Measure::steps,
    Measure::goal,
    Measure::cumulative_discounted_return,
    Measure::concrete_value,
    Measure::abstract_value,
    Measure::policy_concrete,
    Measure::policy_abstract,
    Measure::policy_past,
};

bool is_value(Measure m) {
  return m == Measure::concrete_value || m == Measure::abstract_value;
}

bool is_policy(Measure m) {
  return m == Measure::policy_concrete || m == Measure::policy_abstract ||
         m == Measure::policy_past;
}

double value_of(const agents::EpisodeStatistics& e, Measure m) {
  switch (m) {
    case Measure::discounted_return:
    case Measure::cumulative_discounted_return:
      return e.discounted_return;
    case Measure::total_return:
      return e.total_reward;
    case Measure::steps:
      return static_cast<double>(e.steps);
    case Measure::goal:
      return e.goal_reached ? 1.0 : 0.0;
    case Measure::concrete_value:
      return e.concrete_value;
    case Measure::abstract_value:
      return e.abstract_value;
    case Measure::policy_concrete:
      return e.policy == agents::PolicyKind::concrete ? 1.0 : 0.0;
    case Measure::policy_abstract:
      return e.policy == agents::PolicyKind::abstract ? 1.0 : 0.0;
    case Measure::policy_past:
      return e.policy == agents::PolicyKind::past ? 1.0 : 0.0;
  }
  return nan;
}

}  // namespace

const char* to_string(Measure measure) {
  switch (measure) {
    case Measure::discounted_return:
      return "discounted_return";
    case Measure::total_return:
      return "return";
    case Measure::steps:
      return "steps";
    case Measure::goal:
      return "goal";
    case Measure::cumulative_discounted_return:
      return "cumulative_discounted_return";
    case Measure::concrete_value:
      return "concrete_value";
    case Measure::abstract_value:
      return "abstract_value";
    case Measure::policy_concrete:
      return "policy_concrete";
    case Measure::policy_abstract:
      return "policy_abstract";
    case Measure::policy_past:
      return "policy_past";
  }
  return "?";
}

bool is_smoothed(Measure measure) {
  return !is_value(measure) && measure != Measure::cumulative_discounted_return;
}

std::vector<Measure> measures_of(const RunGroup& group) {
  std::vector<Measure> out;
  for (Measure m : all_measures) {
    if (is_policy(m) && group.part->algorithm != Algorithm::s2l) continue;
    if (is_value(m)) {
      bool evaluated = false;
      for (const StoredRun* run : group.runs)
        for (const agents::EpisodeStatistics& e : run->episodes)
          evaluated |= !std::isnan(value_of(e, m));
      if (!evaluated) continue;
    }
    out.push_back(m);
  }
  return out;
}

MeasureSeries measure_series(const RunGroup& group, Measure measure) {
  MeasureSeries s;
  if (is_value(measure)) {
    std::set<std::size_t> evaluated;
    for (const StoredRun* run : group.runs)
      for (const agents::EpisodeStatistics& e : run->episodes)
        if (!std::isnan(value_of(e, measure))) evaluated.insert(e.episode);
    s.episodes.assign(evaluated.begin(), evaluated.end());
  } else {
    std::size_t longest = 0;
    for (const StoredRun* run : group.runs) longest = std::max(longest, run->episodes.size());
    s.episodes.resize(longest);
    std::iota(s.episodes.begin(), s.episodes.end(), std::size_t{0});
  }
  for (const StoredRun* run : group.runs) {
    std::vector<double> values(s.episodes.size(), nan);
    for (std::size_t k = 0; k < s.episodes.size(); ++k)
      if (s.episodes[k] < run->episodes.size())
        values[k] = value_of(run->episodes[s.episodes[k]], measure);
    if (measure == Measure::cumulative_discounted_return)
      std::partial_sum(values.begin(), values.end(), values.begin());
    s.values.push_back(std::move(values));
  }
  return s;
}

std::vector<Curve> all_curves(const std::vector<RunGroup>& groups,
                              const std::vector<std::size_t>& windows) {
  std::vector<Curve> out;
  for (const RunGroup& group : groups) {
    for (Measure m : measures_of(group)) {
      const MeasureSeries s = measure_series(group, m);
      std::vector<std::size_t> sizes{1};
      if (is_smoothed(m))
        for (std::size_t w : windows)
          if (w > 1) sizes.push_back(w);
      for (std::size_t w : sizes) out.push_back({&group, m, w, s.episodes, curve(s.values, w)});
    }
  }
  return out;
}

void write_curves_csv(std::ostream& out, const StoredStudy& study,
                      const std::vector<Curve>& curves) {
  const std::vector<std::string> task_names = task_parameter_names(study);
  const std::vector<std::string> swept_names = swept_parameter_names(study);
  out << "domain,task";
  for (const std::string& name : task_names) out << ',' << csv_field("task." + name);
  out << ",part,algorithm";
  for (const std::string& name : swept_names) out << ',' << csv_field("param." + name);
  out << ",measure,window,episode,n,mean,sd,ci95\n";
  auto value_of_name = [](const Assignments& assignments, const std::string& name) {
    for (const auto& [key, value] : assignments)
      if (key == name) return csv_field(value);
    return std::string();
  };
  for (const Curve& c : curves) {
    const RunGroup& g = *c.group;
    std::string prefix = csv_field(g.domain) + "," + (g.task ? std::to_string(*g.task) : "all");
    for (const std::string& name : task_names)
      prefix += "," + (g.task ? value_of_name(study.tasks[*g.task].parameters, name) : "");
    prefix += "," + csv_field(g.part->name) + "," + to_string(g.part->algorithm);
    for (const std::string& name : swept_names) prefix += "," + value_of_name(g.swept, name);
    prefix += std::string(",") + to_string(c.measure) + "," + std::to_string(c.window) + ",";
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      const Estimate& e = c.points[k];
      out << prefix << c.episodes[k] << ',' << e.n << ',' << csv_number(e.mean) << ','
          << csv_number(e.sd) << ',' << csv_number(e.ci95) << '\n';
    }
  }
}

}  // namespace rmdp::experiment
