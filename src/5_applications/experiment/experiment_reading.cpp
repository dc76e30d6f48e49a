#include "experiment_reading.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <system_error>
#include <utility>

#include "part_keys.hpp"
#include "part_reading.hpp"
#include "sha256.hpp"

namespace rmdp::experiment::detail {
namespace {

namespace fs = std::filesystem;

std::uint64_t read_seed(const toml::node& node, const Place& place) {
  if (const auto* integer = node.as_integer()) {
    if (integer->get() < 0)
      fail(place, "must be at least 0, got " + std::to_string(integer->get()));
    return static_cast<std::uint64_t>(integer->get());
  }
  const auto* text = node.as_string();
  if (text == nullptr)
    fail(place, "must be an integer or a string of decimal digits, got " + type_name(node));
  const std::string& digits = text->get();
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
      }))
    fail(place, "must be a string of decimal digits, got \"" + digits + "\"");
  std::uint64_t seed = 0;
  constexpr std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  for (char c : digits) {
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (seed > (max - digit) / 10) fail(place, "must be below 2^64, got " + digits);
    seed = seed * 10 + digit;
  }
  return seed;
}

std::uint64_t positive_integer(const toml::node& node, const Place& place) {
  const std::int64_t value = integer_value(node, place);
  if (value < 1) fail(place, "must be at least 1, got " + std::to_string(value));
  return static_cast<std::uint64_t>(value);
}

void read_experiment_table(const toml::table& root, const TomlPlaces& places,
                           ExperimentDescription& d) {
  const toml::node& node = required(root, "experiment", "", places);
  const toml::table& table = table_value(node, places.at(node, "experiment"));
  check_known_keys(table, {"name", "seed", "runs", "episodes", "max_steps"}, "experiment", places);
  const toml::node& name = required(table, "name", "experiment", places);
  d.name = string_value(name, places.at(name, "experiment.name"));
  // The name is the default output folder's: one plain path component.
  const bool plain =
      !d.name.empty() && d.name.front() != '.' &&
      std::all_of(d.name.begin(), d.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!plain)
    fail(places.at(name, "experiment.name"),
         "must be letters, digits, '_', '-' and '.' (not first), got \"" + d.name + "\"");
  if (const toml::node* seed = table.get("seed"))
    d.seed = read_seed(*seed, places.at(*seed, "experiment.seed"));
  const toml::node& runs = required(table, "runs", "experiment", places);
  d.runs_place = places.at(runs, "experiment.runs");
  d.runs = positive_integer(runs, d.runs_place);
  if (const toml::node* episodes = table.get("episodes"))
    d.episodes = positive_integer(*episodes, places.at(*episodes, "experiment.episodes"));
  if (const toml::node* max_steps = table.get("max_steps"))
    d.max_steps = positive_integer(*max_steps, places.at(*max_steps, "experiment.max_steps"));
}

/// A task parameter's value as the domain's task assignment takes it.
std::string task_value(const toml::node& node, const Place& place) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return nlohmann::json(f->get()).dump();
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  fail(place,
       "must be a string, a number or a boolean (or an array of them), got " + type_name(node));
}

/// The tasks of one grid table: the cartesian product of its keys' values, keys in sorted order,
/// the first key varying slowest.
std::vector<Assignments> expand_task_grid(const toml::table& grid, const std::string& path,
                                          const TomlPlaces& places) {
  std::vector<Assignments> tasks(1);
  for (auto&& [name, node] : grid) {
    const std::string key = child_key(path, name.str());
    std::vector<std::string> values;
    const auto add = [&](const toml::node& value) {
      const Place place = places.at(value, key);
      std::string text = task_value(value, place);
      if (std::find(values.begin(), values.end(), text) != values.end())
        fail(place, "the grid repeats the value " + text);
      values.push_back(std::move(text));
    };
    if (const toml::array* array = node.as_array()) {
      if (array->empty()) fail(places.at(node, key), "an empty array is a grid of no values");
      for (const toml::node& value : *array) add(value);
    } else {
      add(node);
    }
    if (tasks.size() > max_study_runs / values.size())
      fail(places.at(node, key),
           "the grid has more than " + std::to_string(max_study_runs) + " tasks");
    std::vector<Assignments> product;
    for (const Assignments& task : tasks)
      for (const std::string& value : values) {
        Assignments extended = task;
        extended.emplace_back(std::string(name.str()), value);
        product.push_back(std::move(extended));
      }
    tasks = std::move(product);
  }
  return tasks;
}

std::vector<Assignments> read_tasks(const toml::table& entry, const std::string& path,
                                    const TomlPlaces& places) {
  const toml::node* node = entry.get("tasks");
  if (node == nullptr) return {Assignments{}};
  const std::string key = child_key(path, "tasks");
  if (const toml::table* grid = node->as_table()) return expand_task_grid(*grid, key, places);
  const toml::array* grids = node->as_array();
  if (grids == nullptr)
    fail(places.at(*node, key),
         "must be a table of task parameters or an array of such tables, got " + type_name(*node));
  if (grids->empty()) fail(places.at(*node, key), "an empty array holds no tasks");
  std::vector<Assignments> tasks;
  for (std::size_t i = 0; i < grids->size(); ++i) {
    const toml::node& element = *grids->get(i);
    const std::string element_path = element_key(key, i);
    const toml::table& grid = table_value(element, places.at(element, element_path));
    for (Assignments& task : expand_task_grid(grid, element_path, places))
      tasks.push_back(std::move(task));
  }
  return tasks;
}

DomainDescription read_domain(const fs::path& file, const toml::table& entry,
                              const std::string& path, const TomlPlaces& places) {
  check_known_keys(entry, {"file", "tasks"}, path, places);
  DomainDescription domain;
  const toml::node& node = required(entry, "file", path, places);
  domain.place = places.at(node, child_key(path, "file"));
  domain.file_as_given = string_value(node, domain.place);
  domain.file = (file.parent_path() / domain.file_as_given).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(domain.file, error))
    fail(domain.place, "no such domain file: " + domain.file.string());
  const std::optional<std::string> sha = file_sha256_hex(domain.file);
  if (!sha) fail(domain.place, "cannot read the domain file " + domain.file.string());
  domain.sha256 = *sha;
  domain.tasks = read_tasks(entry, path, places);
  return domain;
}

}  // namespace

ExperimentDescription read_description(const fs::path& file, const toml::table& root,
                                       const TomlPlaces& places) {
  check_known_keys(root, {"experiment", "domain", "defaults", "algorithm"}, "", places);
  ExperimentDescription d;
  d.file = file;
  read_experiment_table(root, places, d);
  const toml::array& domains =
      array_of_tables(required(root, "domain", "", places), "domain", places);
  for (std::size_t i = 0; i < domains.size(); ++i)
    d.domains.push_back(
        read_domain(file, *domains.get(i)->as_table(), element_key("domain", i), places));
  read_parts(root, places, d);
  return d;
}

}  // namespace rmdp::experiment::detail
