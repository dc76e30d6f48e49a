#include "transfer_sources.hpp"

#include <algorithm>
#include <set>
#include <system_error>

#include "part_keys.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment::detail {
namespace {

namespace fs = std::filesystem;

fs::path canonical_or_same(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  return error ? path : canonical;
}

/// "keys_doors.rmdp, goal=c14": a task as messages name it.
std::string task_text(const StudyTask& task) {
  std::string text = task.domain_file.filename().string();
  for (const auto& [name, value] : task.parameters) text += ", " + name + "=" + value;
  return text;
}

/// "a", "a and b", "a, b and c".
std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return text;
}

const nlohmann::json& value_at(const GridPoint& point, const std::string& key) {
  static const nlohmann::json none;
  for (const auto& [name, value] : point)
    if (name == key) return *value;
  return none;
}

/// A task's parameters less those in `vary`: two tasks with equal rests differ in `vary` only.
Assignments without(const Assignments& parameters, const std::vector<std::string>& vary) {
  Assignments rest;
  for (const auto& assignment : parameters)
    if (std::find(vary.begin(), vary.end(), assignment.first) == vary.end())
      rest.push_back(assignment);
  return rest;
}

[[noreturn]] void fail_no_grid_point(const PartDescription& target, const std::string& key,
                                     const std::string& value, const std::string& source,
                                     const std::vector<std::string>& values) {
  fail(target.transfer->from_place,
       target.name + " has " + key + " = " + value + ", which no grid point of the source part " +
           source + " has (it sweeps " + key + " over " + joined(values) +
           "): a transfer takes the source grid point with the target's values of its swept keys");
}

}  // namespace

std::vector<GridPoint> grid_points(const PartDescription& part) {
  std::vector<GridPoint> points(1);
  for (const auto& [key, values] : part.parameters) {
    std::vector<GridPoint> next;
    for (const GridPoint& point : points)
      for (const nlohmann::json& value : values.values) {
        GridPoint extended = point;
        extended.emplace_back(key, &value);
        next.push_back(std::move(extended));
      }
    points = std::move(next);
  }
  return points;
}

std::size_t source_grid_point(const PartDescription& target, const GridPoint& point,
                              const PartDescription& source) {
  const std::vector<std::string> swept = source.swept();
  for (const std::string& key : swept) {
    const std::vector<nlohmann::json>& values = source.parameters.at(key).values;
    const nlohmann::json& wanted = value_at(point, key);
    if (std::find(values.begin(), values.end(), wanted) != values.end()) continue;
    std::vector<std::string> texts;
    for (const nlohmann::json& value : values) texts.push_back(assignment_text(value));
    fail_no_grid_point(target, key, assignment_text(wanted), source.name, texts);
  }
  // A grid is the product of its keys' values, so a point with every wanted value exists.
  const std::vector<GridPoint> points = grid_points(source);
  for (std::size_t g = 0; g < points.size(); ++g)
    if (std::all_of(swept.begin(), swept.end(), [&](const std::string& key) {
          return value_at(points[g], key) == value_at(point, key);
        }))
      return g;
  return 0;
}

Assignments other_source_grid_point(const PartDescription& target, const GridPoint& point,
                                    const StudyPart& source, const Study& other) {
  Assignments wanted;
  for (const std::string& key : source.swept) {
    const std::string value = assignment_text(value_at(point, key));
    std::vector<std::string> values;
    for (const RunSpec& run : other.runs) {
      if (run.part != source.name) continue;
      for (const auto& [name, text] : run.swept)
        if (name == key && std::find(values.begin(), values.end(), text) == values.end())
          values.push_back(text);
    }
    if (std::find(values.begin(), values.end(), value) == values.end())
      fail_no_grid_point(target, key, value,
                         source.name + " of " + target.transfer->experiment_as_given, values);
    wanted.emplace_back(key, value);
  }
  return wanted;
}

SourceTasks::SourceTasks(const TransferDescription& t, const std::vector<StudyTask>& targets,
                         const std::vector<StudyTask>& candidates, bool other)
    : t_(t), candidates_(candidates), other_(other) {
  if (!t.vary.empty()) check_vary(targets);
}

/// Each name of `vary` must be a parameter of some candidate task of each target's domain file
/// (a domain file without candidates is reported, task by task, by `of`).
void SourceTasks::check_vary(const std::vector<StudyTask>& targets) const {
  std::set<fs::path> checked;
  for (const StudyTask& target : targets) {
    const fs::path& domain = canonical(target.domain_file);
    if (!checked.insert(domain).second) continue;
    std::vector<std::string> names;
    bool any = false;
    for (const StudyTask& candidate : candidates_) {
      if (canonical(candidate.domain_file) != domain) continue;
      any = true;
      for (const auto& [name, value] : candidate.parameters)
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    if (!any) continue;
    for (std::size_t i = 0; i < t_.vary.size(); ++i) {
      if (std::find(names.begin(), names.end(), t_.vary[i]) != names.end()) continue;
      const std::string close = close_name(t_.vary[i], names);
      fail(t_.vary_places[i],
           "no task of " + target.domain_file.filename().string() +
               (other_ ? " in " + t_.experiment_as_given : std::string()) +
               " has a task parameter named \"" + t_.vary[i] + "\"" +
               (close.empty() ? std::string() : "; did you mean " + close + "?"));
    }
  }
}

std::vector<SourceRun> SourceTasks::of(const StudyTask& task) const {
  const fs::path& domain = canonical(task.domain_file);
  const Assignments rest = without(task.parameters, t_.vary);
  std::vector<SourceRun> sources;
  for (const StudyTask& candidate : candidates_) {
    if (canonical(candidate.domain_file) != domain) continue;
    if (!t_.vary.empty() && without(candidate.parameters, t_.vary) != rest) continue;
    const bool own =
        other_ ? candidate.parameters == task.parameters : candidate.index == task.index;
    if (own && !t_.include_own_task) continue;
    sources.push_back(SourceRun{"", candidate.index, 0, other_ ? t_.results : fs::path(),
                                other_ ? t_.results_as_given : std::string()});
  }
  if (sources.empty())
    fail(t_.vary.empty() ? t_.place : t_.vary_place,
         "task " + std::to_string(task.index) + " (" + task_text(task) + ") has no " +
             (t_.include_own_task ? "" : "other ") + "task of the same domain file" +
             (t_.vary.empty() ? std::string()
                              : " equal to it on every task parameter but " + joined(t_.vary)) +
             " to transfer from" + (other_ ? " in " + t_.experiment_as_given : std::string()));
  return sources;
}

/// The canonical path of a domain file, looked up once.
const fs::path& SourceTasks::canonical(const fs::path& file) const {
  auto found = canonical_.find(file);
  if (found == canonical_.end()) found = canonical_.emplace(file, canonical_or_same(file)).first;
  return found->second;
}

}  // namespace rmdp::experiment::detail
