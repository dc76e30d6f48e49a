#include "part_reading.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <string>
#include <utility>

#include "part_keys.hpp"

namespace rmdp::experiment::detail {
namespace {

/// The node of `key` for an entry: its own, else [defaults]'s; with the path it is named by.
struct Found {
  const toml::node* node = nullptr;
  std::string path;
};

class EntryReader {
 public:
  EntryReader(const toml::table& entry, std::string path, const toml::table* defaults,
              const TomlPlaces& places)
      : entry_(entry), path_(std::move(path)), defaults_(defaults), places_(places) {}

  Found find(std::string_view key) const {
    if (const toml::node* node = entry_.get(key)) return {node, child_key(path_, key)};
    if (defaults_ != nullptr)
      if (const toml::node* node = defaults_->get(key)) return {node, child_key("defaults", key)};
    return {};
  }
  Place at(const Found& found) const { return places_.at(*found.node, found.path); }
  const toml::table& entry() const { return entry_; }
  const std::string& path() const { return path_; }
  const TomlPlaces& places() const { return places_; }

 private:
  const toml::table& entry_;
  std::string path_;
  const toml::table* defaults_;
  const TomlPlaces& places_;
};

/// " (for algorithm[1])" when `key` is not the entry's own (it came from [defaults]).
std::string entry_hint(const std::string& key, const std::string& entry) {
  return key.starts_with(entry + ".") ? std::string() : " (for " + entry + ")";
}

bool simple_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

void read_save(const EntryReader& r, PartDescription& part) {
  const Found found = r.find("save");
  if (found.node == nullptr) return;
  const toml::array& names = array_value(*found.node, r.at(found));
  for (const toml::node& node : names) {
    const Place place = r.places().at(node, found.path);
    const std::string name = string_value(node, place);
    if (name == "abstract_policy")
      part.save_abstract_policy = true;
    else if (name == "q")
      part.save_q = true;
    else
      fail(place, "must name abstract_policy or q, got \"" + name + "\"");
    // A run would otherwise silently keep nothing of what the file asked for.
    if (name == "abstract_policy" && part.algorithm == Algorithm::sarsa)
      fail(place, "sarsa learns no abstract policy to save" + entry_hint(found.path, r.path()));
    if (name == "q" && part.algorithm == Algorithm::active)
      fail(place, "active learns no concrete Q to save" + entry_hint(found.path, r.path()));
  }
}

/// Refuses linked action variables where an abstract policy goes through a policy file: saving
/// one, or reusing past ones (transfer::bind_past_policy refuses linked targets).
void check_linked_policy_files(const EntryReader& r, const PartDescription& part) {
  const ParameterValues& values = part.parameters.at("action_variables");
  for (std::size_t i = 0; i < values.values.size() && i < values.places.size(); ++i) {
    if (values.values[i] != "linked") continue;
    const std::string hint = entry_hint(values.places[i].key, r.path());
    if (part.save_abstract_policy) fail(values.places[i], std::string(linked_not_saved) + hint);
    if (part.transfer)
      fail(values.places[i],
           "a part with transfer cannot use linked action variables: past policies come from "
           "policy files, which hold fresh ones only" +
               hint);
  }
}

/// `vary`: a non-empty list of distinct task parameter names (which ones the tasks have is
/// checked when the study is expanded, against the source tasks).
void read_vary(const toml::node& node, const std::string& key, const TomlPlaces& places,
               TransferDescription& t) {
  t.vary_place = places.at(node, key);
  const toml::array& names = array_value(node, t.vary_place);
  if (names.empty())
    fail(t.vary_place,
         "an empty array varies no task parameter; leave vary out to transfer from every task "
         "of the same domain file");
  for (const toml::node& element : names) {
    const Place place = places.at(element, key);
    std::string name = string_value(element, place);
    if (std::find(t.vary.begin(), t.vary.end(), name) != t.vary.end())
      fail(place, "repeats the task parameter " + name);
    t.vary.push_back(std::move(name));
    t.vary_places.push_back(place);
  }
}

TransferDescription read_transfer(const ExperimentDescription& d, const toml::node& node,
                                  const std::string& path, const TomlPlaces& places) {
  TransferDescription t;
  t.place = places.at(node, path);
  const toml::table& table = table_value(node, t.place);
  check_known_keys(table, {"from", "tasks", "vary", "experiment", "results"}, path, places);
  const toml::node& from = required(table, "from", path, places);
  t.from_place = places.at(from, child_key(path, "from"));
  t.from = string_value(from, t.from_place);
  if (const toml::node* tasks = table.get("tasks")) {
    const Place place = places.at(*tasks, child_key(path, "tasks"));
    const std::string which = string_value(*tasks, place);
    if (which != "others" && which != "all")
      fail(place, "must be others (leave-one-out) or all, got \"" + which + "\"");
    t.include_own_task = which == "all";
  }
  if (const toml::node* vary = table.get("vary"))
    read_vary(*vary, child_key(path, "vary"), places, t);
  const toml::node* experiment = table.get("experiment");
  const toml::node* results = table.get("results");
  if (experiment != nullptr) {
    t.experiment_place = places.at(*experiment, child_key(path, "experiment"));
    t.experiment_as_given = string_value(*experiment, t.experiment_place);
    t.experiment = (d.file.parent_path() / t.experiment_as_given).lexically_normal();
    if (results == nullptr)
      fail(places.at(table, child_key(path, "results")),
           "required with experiment: the output folder of that experiment's runs");
  }
  if (results != nullptr) {
    const Place place = places.at(*results, child_key(path, "results"));
    if (experiment == nullptr)
      fail(place, "names another experiment's output folder: give its experiment file too");
    t.results_as_given = string_value(*results, place);
    t.results = (d.file.parent_path() / t.results_as_given).lexically_normal();
  }
  return t;
}

void read_part_parameters(const ExperimentDescription& d, const EntryReader& r,
                          PartDescription& part) {
  for (const std::string& key : parameter_keys()) {
    const Found found = r.find(key);
    ParameterValues values;
    if (found.node != nullptr) {
      values = read_parameter(key, *found.node, found.path, r.places());
    } else if (key == "episodes" && !d.episodes.is_null()) {
      values.values.push_back(d.episodes);
    } else if (key == "max_steps" && !d.max_steps.is_null()) {
      values.values.push_back(d.max_steps);
    } else {
      values.values.push_back(builtin_default(key, part.transfer.has_value()));
    }
    part.parameters.emplace(key, std::move(values));
  }
}

PartDescription read_part(const ExperimentDescription& d, const EntryReader& r) {
  check_known_keys(r.entry(), entry_keys(), r.path(), r.places());
  PartDescription part;
  const toml::node& name = required(r.entry(), "name", r.path(), r.places());
  part.place = r.places().at(name, child_key(r.path(), "name"));
  part.name = string_value(name, part.place);
  if (!simple_name(part.name))
    fail(part.place, "must be letters, digits, '_' and '-', got \"" + part.name + "\"");
  const Found algorithm = r.find("algorithm");
  if (algorithm.node == nullptr)
    fail(r.places().at(r.entry(), child_key(r.path(), "algorithm")), "required key is missing");
  const std::string algorithm_name = string_value(*algorithm.node, r.at(algorithm));
  const std::optional<Algorithm> chosen = algorithm_from_name(algorithm_name);
  if (!chosen)
    fail(r.at(algorithm), "must be sarsa, active, passive or s2l, got \"" + algorithm_name + "\"");
  part.algorithm = *chosen;
  if (const toml::node* transfer = r.entry().get("transfer")) {
    part.transfer = read_transfer(d, *transfer, child_key(r.path(), "transfer"), r.places());
    if (part.algorithm != Algorithm::s2l)
      fail(part.transfer->place, std::string("only s2l reuses past policies; this entry's "
                                             "algorithm is ") +
                                     to_string(part.algorithm));
  }
  read_save(r, part);
  read_part_parameters(d, r, part);
  check_linked_policy_files(r, part);
  return part;
}

/// [defaults] as JSON: a parameter as part entries hold it (one value or the grid), algorithm
/// and save as written.
nlohmann::json defaults_json(const toml::table& defaults, const TomlPlaces& places) {
  nlohmann::json j = nlohmann::json::object();
  const std::vector<std::string>& parameters = parameter_keys();
  for (auto&& [name, node] : defaults) {
    const std::string key(name.str());
    const std::string path = child_key("defaults", key);
    if (std::find(parameters.begin(), parameters.end(), key) != parameters.end()) {
      const ParameterValues values = read_parameter(key, node, path, places);
      j[key] = values.swept() ? nlohmann::json(values.values) : values.values.front();
    } else if (key == "save") {
      nlohmann::json names = nlohmann::json::array();
      for (const toml::node& element : array_value(node, places.at(node, path)))
        names.push_back(string_value(element, places.at(element, path)));
      j[key] = names;
    } else {
      j[key] = string_value(node, places.at(node, path));
    }
  }
  return j;
}

}  // namespace

void read_parts(const toml::table& root, const TomlPlaces& places, ExperimentDescription& d) {
  const toml::table* defaults = nullptr;
  if (const toml::node* node = root.get("defaults")) {
    defaults = &table_value(*node, places.at(*node, "defaults"));
    for (const char* own : {"name", "transfer"})
      if (const toml::node* key = defaults->get(own))
        fail(places.at(*key, child_key("defaults", own)),
             "belongs to one algorithm entry, not to [defaults]");
    std::vector<std::string> keys;
    for (const std::string& key : entry_keys())
      if (key != "name" && key != "transfer") keys.push_back(key);
    check_known_keys(*defaults, keys, "defaults", places);
    d.defaults = defaults_json(*defaults, places);
  }
  const toml::array& list =
      array_of_tables(required(root, "algorithm", "", places), "algorithm", places);
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const EntryReader reader(*list.get(i)->as_table(), element_key("algorithm", i), defaults,
                             places);
    PartDescription part = read_part(d, reader);
    const auto [at, added] = seen.emplace(part.name, i);
    if (!added)
      fail(part.place, "duplicate name \"" + part.name + "\" (also algorithm[" +
                           std::to_string(at->second) + "])");
    d.parts.push_back(std::move(part));
  }
}

std::vector<std::string> PartDescription::swept() const {
  std::vector<std::string> names;
  for (const auto& [key, values] : parameters)
    if (values.swept()) names.push_back(key);
  return names;
}

}  // namespace rmdp::experiment::detail
