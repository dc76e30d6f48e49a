// Study::resolved_json: the experiment as read, every default filled in, as canonical JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "study_expansion.hpp"

namespace rmdp::experiment::detail {
namespace {

nlohmann::json part_json(const PartDescription& part) {
  nlohmann::json entry;
  entry["name"] = part.name;
  entry["algorithm"] = to_string(part.algorithm);
  for (const auto& [key, values] : part.parameters)
    entry[key] = values.swept() ? nlohmann::json(values.values) : values.values.front();
  nlohmann::json save = nlohmann::json::array();
  if (part.save_abstract_policy) save.push_back("abstract_policy");
  if (part.save_q) save.push_back("q");
  entry["save"] = save;
  entry["transfer"] = nullptr;
  if (part.transfer) {
    const TransferDescription& t = *part.transfer;
    entry["transfer"] = {{"from", t.from},
                         {"tasks", t.include_own_task ? "all" : "others"},
                         {"experiment", t.experiment_as_given},
                         {"results", t.results_as_given}};
    // Only when set, so that the resolved experiment of a file without it stays as it was.
    if (!t.vary.empty()) entry["transfer"]["vary"] = t.vary;
  }
  return entry;
}

}  // namespace

std::string resolved_experiment_json(const ExperimentDescription& d) {
  nlohmann::json resolved;
  resolved["experiment"] = {{"name", d.name},
                            {"seed", std::to_string(d.seed)},
                            {"runs", d.runs},
                            {"episodes", d.episodes},
                            {"max_steps", d.max_steps}};
  // The file's own tables beside the resolved entries, so that first_difference names the key
  // a user edited ([experiment] episodes) before the entries it sets.
  resolved["defaults"] = d.defaults;
  nlohmann::json domains = nlohmann::json::array();
  for (const DomainDescription& domain : d.domains) {
    nlohmann::json tasks = nlohmann::json::array();
    for (const Assignments& task : domain.tasks) {
      nlohmann::json parameters = nlohmann::json::object();
      for (const auto& [name, value] : task) parameters[name] = value;
      tasks.push_back(parameters);
    }
    domains.push_back(
        {{"file", domain.file_as_given}, {"sha256", domain.sha256}, {"tasks", tasks}});
  }
  resolved["domain"] = domains;
  nlohmann::json parts = nlohmann::json::array();
  for (const PartDescription& part : d.parts) parts.push_back(part_json(part));
  resolved["algorithm"] = parts;
  return resolved.dump();
}

}  // namespace rmdp::experiment::detail
