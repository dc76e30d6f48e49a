#include "rmdp/5_applications/experiment/report_groups.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace rmdp::experiment {

std::vector<std::string> task_domains(const StoredStudy& study) {
  std::vector<std::string> domains;
  for (const StudyTask& task : study.tasks) domains.push_back(task.domain_file.stem().string());
  std::vector<bool> seen(study.tasks.size(), false);
  for (const StoredRun& run : study.runs) {
    if (run.task >= domains.size() || seen[run.task]) continue;
    domains[run.task] = run.domain;
    seen[run.task] = true;
  }
  return domains;
}

std::string task_label(const StudyTask& task) {
  if (task.parameters.empty()) return "task " + std::to_string(task.index);
  return assignments_label(task.parameters);
}

std::string assignments_label(const Assignments& assignments) {
  std::string label;
  for (const auto& [key, value] : assignments)
    label += (label.empty() ? "" : " ") + key + "=" + value;
  return label;
}

namespace {

// The grid points of each part, numbered in the order of their first run.
std::map<std::string, std::vector<Assignments>> grid_points(const StoredStudy& study) {
  std::map<std::string, std::vector<Assignments>> points;
  for (const StoredRun& run : study.runs) {
    std::vector<Assignments>& known = points[run.part];
    if (std::find(known.begin(), known.end(), run.swept) == known.end()) known.push_back(run.swept);
  }
  return points;
}

// The groups of `tasks` (one task, or all of a domain's) in part and grid point order.
void add_groups(const StoredStudy& study, const std::string& domain,
                std::optional<std::size_t> task, const std::vector<std::size_t>& tasks,
                const std::map<std::string, std::vector<Assignments>>& points,
                std::vector<RunGroup>& out) {
  for (const StudyPart& part : study.parts) {
    const auto known = points.find(part.name);
    if (known == points.end()) continue;
    for (std::size_t p = 0; p < known->second.size(); ++p) {
      RunGroup group{domain, task, &part, p, known->second[p], {}};
      for (const StoredRun& run : study.runs)
        if (run.part == part.name && run.swept == group.swept &&
            std::find(tasks.begin(), tasks.end(), run.task) != tasks.end())
          group.runs.push_back(&run);
      if (!group.runs.empty()) out.push_back(std::move(group));
    }
  }
}

}  // namespace

std::vector<RunGroup> group_runs(const StoredStudy& study) {
  const std::vector<std::string> domains = task_domains(study);
  const std::map<std::string, std::vector<Assignments>> points = grid_points(study);
  // Domains are told apart by their file: two files may declare domains of the same name.
  std::vector<std::string> files;
  for (const StudyTask& task : study.tasks)
    if (std::find(files.begin(), files.end(), task.domain_file.string()) == files.end())
      files.push_back(task.domain_file.string());
  std::vector<RunGroup> out;
  for (const std::string& file : files) {
    std::vector<std::size_t> tasks;
    for (const StudyTask& task : study.tasks)
      if (task.domain_file.string() == file) tasks.push_back(task.index);
    for (std::size_t t : tasks) add_groups(study, domains[t], t, {t}, points, out);
    if (tasks.size() > 1)
      add_groups(study, domains[tasks.front()], std::nullopt, tasks, points, out);
  }
  return out;
}

}  // namespace rmdp::experiment
