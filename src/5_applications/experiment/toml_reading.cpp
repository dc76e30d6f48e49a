#include "toml_reading.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include "rmdp/5_applications/experiment/experiment_file.hpp"

namespace rmdp::experiment::detail {
namespace {

constexpr std::string_view override_prefix = "<override>";

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

void fail(const Place& place, const std::string& problem) {
  const std::filesystem::path file = place.file ? *place.file : std::filesystem::path();
  if (place.override_number != 0) {
    const bool same = place.key.empty() || place.key == place.override_target;
    throw ExperimentFileError(file, place.override_number, place.override_key,
                              same ? problem : place.key + ": " + problem);
  }
  throw ExperimentFileError(file, place.line, place.column, place.key, problem);
}

std::string override_source(std::size_t number) {
  return std::string(override_prefix) + std::to_string(number);
}

TomlPlaces::TomlPlaces(std::filesystem::path file)
    : file_(std::make_shared<const std::filesystem::path>(std::move(file))) {}

void TomlPlaces::add_override(std::size_t number, OverrideNames names) {
  overrides_[number] = std::move(names);
}

Place TomlPlaces::at(const toml::source_region& source, std::string key) const {
  Place place;
  place.file = file_;
  place.key = std::move(key);
  if (source.path && source.path->starts_with(override_prefix)) {
    place.override_number =
        std::strtoull(source.path->c_str() + override_prefix.size(), nullptr, 10);
    const auto found = overrides_.find(place.override_number);
    if (found != overrides_.end()) {
      place.override_key = found->second.key;
      place.override_target = found->second.target;
    }
    return place;
  }
  place.line = source.begin.line;
  place.column = source.begin.column;
  return place;
}

toml::table parse_toml_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file))
    throw ExperimentFileError(file, 0, 0, "", "cannot read the experiment file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return toml::parse(text.str(), file.string());
  } catch (const toml::parse_error& e) {
    // toml++ capitalises its messages; ours start in lower case after the place.
    std::string problem(e.description());
    if (!problem.empty())
      problem[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(problem[0])));
    throw ExperimentFileError(file, e.source().begin.line, e.source().begin.column, "", problem);
  }
}

std::string child_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

std::string element_key(const std::string& prefix, std::size_t index) {
  return prefix + "[" + std::to_string(index) + "]";
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string close_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 0;
  for (const std::string& candidate : candidates) {
    const std::size_t d = edit_distance(name, candidate);
    if (best.empty() || d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  const std::size_t limit = name.size() <= 3 ? 1 : name.size() <= 8 ? 2 : 3;
  return best_distance <= limit ? best : std::string();
}

void check_known_keys(const toml::table& table, const std::vector<std::string>& allowed,
                      const std::string& prefix, const TomlPlaces& places) {
  for (auto&& [name, node] : table) {
    (void)node;
    if (std::find(allowed.begin(), allowed.end(), name.str()) != allowed.end()) continue;
    const std::string close = close_name(name.str(), allowed);
    fail(places.at(name, child_key(prefix, name.str())),
         "unknown key" + (close.empty() ? " (known: " + joined(allowed) + ")"
                                        : "; did you mean " + close + "?"));
  }
}

const toml::node& required(const toml::table& table, std::string_view name,
                           const std::string& prefix, const TomlPlaces& places) {
  const toml::node* node = table.get(name);
  if (node == nullptr) fail(places.at(table, child_key(prefix, name)), "required key is missing");
  return *node;
}

std::string string_value(const toml::node& node, const Place& place) {
  if (const auto* value = node.as_string()) return value->get();
  fail(place, "must be a string, got " + type_name(node));
}

std::int64_t integer_value(const toml::node& node, const Place& place) {
  if (const auto* value = node.as_integer()) return value->get();
  fail(place, "must be an integer, got " + type_name(node));
}

const toml::table& table_value(const toml::node& node, const Place& place) {
  if (const auto* value = node.as_table()) return *value;
  fail(place, "must be a table, got " + type_name(node));
}

const toml::array& array_value(const toml::node& node, const Place& place) {
  if (const auto* value = node.as_array()) return *value;
  fail(place, "must be an array, got " + type_name(node));
}

const toml::array& array_of_tables(const toml::node& node, const std::string& key,
                                   const TomlPlaces& places) {
  const toml::array* array = node.as_array();
  if (array != nullptr && array->empty()) fail(places.at(node, key), "needs at least one entry");
  if (array == nullptr || !array->is_array_of_tables())
    fail(places.at(node, key),
         "must be an array of tables ([[" + key + "]]), got " + type_name(node));
  return *array;
}

}  // namespace rmdp::experiment::detail
