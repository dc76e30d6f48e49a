#pragma once
// The keys of an algorithm entry of an experiment file: their types, ranges (checked as the
// learners check them), built-in defaults, and how a value sets a run. Internal to the
// experiment module.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment_description.hpp"
#include "rmdp/5_applications/experiment/study.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment::detail {

/// Why an entry of linked action variables cannot save its abstract policy (a problem text).
inline constexpr const char* linked_not_saved =
    "an abstract policy of linked action variables cannot be saved (policy files hold fresh ones "
    "only)";

/// Every key an algorithm entry (or [defaults]) may have, in the order the documentation lists.
const std::vector<std::string>& entry_keys();

/// The keys that take one value per grid point (everything but name, algorithm, save, transfer).
const std::vector<std::string>& parameter_keys();

/// The value a parameter has when neither the entry, [defaults] nor [experiment] sets it; null
/// for "the task's" or "every type". initial_temperature is 10 with transfer, else 0.
nlohmann::json builtin_default(std::string_view key, bool with_transfer);

/// The values of parameter `key` written at `node`: one value, or a grid (an array; an array of
/// arrays for the list-valued keys). Each value is checked as the learners check it.
ParameterValues read_parameter(std::string_view key, const toml::node& node,
                               const std::string& path, const TomlPlaces& places);

/// Sets parameter `key` of `run` to `value` (a value read_parameter or builtin_default gave).
void apply_parameter(std::string_view key, const nlohmann::json& value, RunSpec& run);

/// AbstractionSettings::explore_except in its text form: an array of "PREDICATE:ACTION".
nlohmann::json exclusions_json(const std::vector<abstraction::ExploreExclusion>& exclusions);

/// The algorithm of its name ("sarsa", "active", "passive", "s2l").
std::optional<Algorithm> algorithm_from_name(std::string_view name);

/// A value as Assignments spell it: a string without quotes, a number in its shortest form, a
/// list as JSON.
std::string assignment_text(const nlohmann::json& value);

}  // namespace rmdp::experiment::detail
