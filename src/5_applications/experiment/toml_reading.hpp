#pragma once
// Reading TOML with toml++: the file's tree, places of its nodes for error messages, key and type
// checks. Internal to the experiment module (toml++ stays out of the public headers).

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "experiment_description.hpp"

namespace rmdp::experiment::detail {

/// What an override's values are reported as: its key as given and the key it sets.
struct OverrideNames {
  std::string key;
  std::string target;
};

/// The source path toml++ records for the nodes of override `number` (from 1).
std::string override_source(std::size_t number);

/// Places of the nodes of one experiment file (and of the overrides applied to it).
class TomlPlaces {
 public:
  explicit TomlPlaces(std::filesystem::path file);
  void add_override(std::size_t number, OverrideNames names);
  Place at(const toml::source_region& source, std::string key) const;
  Place at(const toml::node& node, std::string key) const { return at(node.source(), key); }
  Place at(const toml::key& name, std::string key) const { return at(name.source(), key); }
  const std::shared_ptr<const std::filesystem::path>& file() const { return file_; }

 private:
  std::shared_ptr<const std::filesystem::path> file_;
  std::map<std::size_t, OverrideNames> overrides_;
};

/// The file's tree; a syntax error is an ExperimentFileError at toml++'s position.
toml::table parse_toml_file(const std::filesystem::path& file);

/// `prefix.key`, or `key` at the top.
std::string child_key(const std::string& prefix, std::string_view key);
/// `prefix[index]`.
std::string element_key(const std::string& prefix, std::size_t index);

/// "an integer", "a string", ... for messages.
std::string type_name(const toml::node& node);

/// Fails at the first key of `table` that is not `allowed`, suggesting a close one.
void check_known_keys(const toml::table& table, const std::vector<std::string>& allowed,
                      const std::string& prefix, const TomlPlaces& places);

/// The closest of `candidates` to `name` when it is a likely misspelling; empty otherwise.
std::string close_name(std::string_view name, const std::vector<std::string>& candidates);

/// The node of a required key; fails at `table` when it is missing.
const toml::node& required(const toml::table& table, std::string_view name,
                           const std::string& prefix, const TomlPlaces& places);

/// Values of the expected type, or a failure naming the type found.
std::string string_value(const toml::node& node, const Place& place);
std::int64_t integer_value(const toml::node& node, const Place& place);
const toml::table& table_value(const toml::node& node, const Place& place);
const toml::array& array_value(const toml::node& node, const Place& place);
/// `node` as an array of tables with at least one element ([[key]]).
const toml::array& array_of_tables(const toml::node& node, const std::string& key,
                                   const TomlPlaces& places);

}  // namespace rmdp::experiment::detail
