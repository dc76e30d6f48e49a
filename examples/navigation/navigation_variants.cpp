#include "navigation_variants.hpp"

#include <algorithm>
#include <set>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace navigation_claims {

namespace {

namespace fs = std::filesystem;
using rmdp::experiment::Assignments;
using rmdp::experiment::StoredRun;
using rmdp::experiment::StoredStudy;

// The abstraction settings at their defaults, as the runs' swept values spell them (a string as
// itself, anything else as JSON): a sweep such as explore_all = [false, true] labels its default
// point by the other settings alone. Derived from AbstractionSettings' own defaults.
const std::map<std::string, std::string>& abstraction_defaults() {
  static const std::map<std::string, std::string> defaults = [] {
    const rmdp::abstraction::AbstractionSettings s;
    nlohmann::json exclusions = nlohmann::json::array();
    for (const auto& e : s.explore_except) exclusions.push_back(rmdp::abstraction::to_string(e));
    return std::map<std::string, std::string>{
        {"abstracted_types",
         s.abstracted_types ? nlohmann::json(*s.abstracted_types).dump() : "null"},
        {"left_out_predicates", nlohmann::json(s.left_out_predicates).dump()},
        {"explore_by", nlohmann::json(s.explore_by).dump()},
        {"explore_all", nlohmann::json(s.explore_all).dump()},
        {"explore_except", exclusions.dump()},
        {"semantics", rmdp::abstraction::to_string(s.semantics)},
        {"substitution", rmdp::abstraction::to_string(s.substitution)},
        {"action_variables", rmdp::abstraction::to_string(s.action_variables)}};
  }();
  return defaults;
}

Assignments task_key(const rmdp::experiment::StudyTask& task) {
  Assignments key;
  for (const auto& [name, value] : task.parameters)
    if (name != "goal") key.emplace_back(name, value);
  return key;
}

bool includes(const Assignments& big, const Assignments& small) {
  return std::all_of(small.begin(), small.end(), [&](const auto& pair) {
    return std::find(big.begin(), big.end(), pair) != big.end();
  });
}

// The variants' grid points: one grid point of each part, merged where they agree on the keys
// they share (a part that sweeps nothing, or other keys, joins every point of the others).
std::vector<Assignments> grid(const std::array<std::vector<Assignments>, num_agents>& parts) {
  std::vector<Assignments> points{{}};
  for (const std::vector<Assignments>& part : parts) {
    if (part.empty()) continue;  // a part without runs: check_complete names it
    std::vector<Assignments> next;
    for (const Assignments& p : points)
      for (const Assignments& q : part) {
        Assignments merged = p;
        bool agree = true;
        for (const auto& [name, value] : q) {
          const auto same = std::find_if(merged.begin(), merged.end(),
                                         [&](const auto& m) { return m.first == name; });
          if (same == merged.end())
            merged.emplace_back(name, value);
          else
            agree = agree && same->second == value;
        }
        if (agree && std::find(next.begin(), next.end(), merged) == next.end())
          next.push_back(std::move(merged));
      }
    points = std::move(next);
  }
  return points;
}

// A value as a folder name may hold it: a list's brackets and quotes dropped, its commas '+',
// anything but letters, digits and ._:=+- an underscore.
std::string label_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '[' || c == ']' || c == '"' || c == ' ') continue;
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == ':' || c == '=' || c == '+' || c == '-';
    out += c == ',' ? '+' : safe ? c : '_';
  }
  return out;
}

std::string label_of(const Variant& v, const std::map<std::string, std::string>& task_defaults) {
  std::string label;
  auto add = [&](const Assignments& pairs, const std::map<std::string, std::string>& defaults) {
    for (const auto& [name, value] : pairs) {
      const auto d = defaults.find(name);
      if (d != defaults.end() && d->second == value) continue;
      label += (label.empty() ? "" : ",") + label_text(name + "=" + value);
    }
  };
  add(v.task_parameters, task_defaults);
  add(v.swept, abstraction_defaults());
  return label.empty() ? "default" : label;
}

// Every part on every task of the variant, the same number of runs each.
void check_complete(const StoredStudy& study, const fs::path& folder, const Variant& v) {
  const std::string where =
      folder.string() + ": variant " + v.label + " (" + settings_text(v) + ")";
  std::size_t runs_per_task = 0;
  for (std::size_t a = 0; a < num_agents; ++a) {
    if (v.runs[a].empty())
      throw rmdp::Error(where + " has no runs of the part \"" + agent_id[a] + "\"");
    for (std::size_t t : v.tasks) {
      const auto n = static_cast<std::size_t>(std::count_if(
          v.runs[a].begin(), v.runs[a].end(), [&](const StoredRun* r) { return r->task == t; }));
      if (n == 0)
        throw rmdp::Error(where + " has no runs of the part \"" + agent_id[a] + "\" on goal " +
                          goal_of(study.tasks.at(t)));
      if (runs_per_task == 0) runs_per_task = n;
      if (n != runs_per_task)
        throw rmdp::Error(where + ": the part \"" + agent_id[a] + "\" has " + std::to_string(n) +
                          " runs on goal " + goal_of(study.tasks.at(t)) + ", others " +
                          std::to_string(runs_per_task));
    }
  }
}

std::vector<std::string> goals_of(const StoredStudy& study, const Variant& v) {
  std::vector<std::string> goals;
  for (std::size_t t : v.tasks) goals.push_back(goal_of(study.tasks.at(t)));
  std::sort(goals.begin(), goals.end());
  return goals;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::string goal_of(const rmdp::experiment::StudyTask& task) {
  for (const auto& [name, value] : task.parameters)
    if (name == "goal") return value;
  return {};
}

std::string settings_text(const Variant& v) {
  std::string out;
  for (const Assignments* pairs : {&v.task_parameters, &v.swept})
    for (const auto& [name, value] : *pairs) out += (out.empty() ? "" : ", ") + name + "=" + value;
  return out.empty() ? "the defaults" : out;
}

std::map<std::string, std::string> parameter_defaults(const fs::path& domain_file) {
  std::map<std::string, std::string> defaults;
  const rmdp::dsl::ast::File file = rmdp::dsl::parse_file(domain_file);
  for (const rmdp::dsl::ast::Item& item : file.items)
    if (const auto* p = std::get_if<rmdp::dsl::ast::Parameter>(&item))
      defaults[p->name.name] = p->default_value.name;
  return defaults;
}

std::vector<Variant> group_variants(const StoredStudy& study, const fs::path& folder,
                                    const std::map<std::string, std::string>& parameter_defaults) {
  // The task keys in task order; per key and part, the part's grid points in run order.
  std::vector<std::pair<Assignments, std::array<std::vector<Assignments>, num_agents>>> keys;
  for (const rmdp::experiment::StudyTask& task : study.tasks) {
    const Assignments key = task_key(task);
    if (std::none_of(keys.begin(), keys.end(), [&](const auto& k) { return k.first == key; }))
      keys.push_back({key, {}});
  }
  for (const StoredRun& run : study.runs)
    for (std::size_t a = 0; a < num_agents; ++a) {
      if (run.part != agent_id[a]) continue;
      const Assignments key = task_key(study.tasks.at(run.task));
      auto& points = std::find_if(keys.begin(), keys.end(), [&](const auto& k) {
                       return k.first == key;
                     })->second[a];
      if (std::find(points.begin(), points.end(), run.swept) == points.end())
        points.push_back(run.swept);
    }
  std::vector<Variant> variants;
  for (const auto& [key, part_points] : keys) {
    const std::vector<Assignments> points = grid(part_points);
    if (points.empty())
      throw rmdp::Error(folder.string() +
                        ": the parts sweep a setting with values that never agree, so no variant "
                        "of the tasks with " +
                        settings_text(Variant{"", "", key, {}, {}, {}}) + " has all five parts");
    for (const Assignments& point : points) {
      Variant v;
      v.task_parameters = key;
      v.swept = point;
      for (const rmdp::experiment::StudyTask& task : study.tasks)
        if (task_key(task) == key) v.tasks.push_back(task.index);
      for (const StoredRun& run : study.runs)
        for (std::size_t a = 0; a < num_agents; ++a)
          if (run.part == agent_id[a] && task_key(study.tasks.at(run.task)) == key &&
              includes(point, run.swept))
            v.runs[a].push_back(&run);
      for (auto& runs : v.runs)
        std::stable_sort(runs.begin(), runs.end(), [](const StoredRun* x, const StoredRun* y) {
          return std::pair{x->task, x->run} < std::pair{y->task, y->run};
        });
      variants.push_back(std::move(v));
    }
  }
  std::set<std::string> labels;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    Variant& v = variants[i];
    v.column = "V" + std::to_string(i + 1);
    v.label = label_of(v, parameter_defaults);
    // Two variants that spell the same settings differently (slip = "p0" written or not).
    if (!labels.insert(v.label).second) v.label += "~" + std::to_string(i + 1);
    labels.insert(v.label);
    check_complete(study, folder, v);
  }
  for (const Variant& v : variants)
    if (goals_of(study, v) != goals_of(study, variants.front()))
      throw rmdp::Error(folder.string() + ": variant " + v.label + " has the goals " +
                        joined(goals_of(study, v)) + ", variant " + variants.front().label +
                        " has " + joined(goals_of(study, variants.front())) +
                        " (every variant needs the same goals)");
  return variants;
}

}  // namespace navigation_claims
