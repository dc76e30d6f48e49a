#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rmdp::cli {

/// The command-line flag a library setting is given by (`ExperimentSettings::episodes` ->
/// `--episodes`), or nothing when no flag sets it.
std::optional<std::string_view> flag_of_setting(std::string_view setting);

/// A SettingsError's message as a user of the command line reads it: "--episodes: must be at least
/// 1, got 0" when the setting has a flag (and the settings the problem names in parentheses
/// written as their flags, as with_flag_names() does), the library's own message otherwise.
std::string settings_message(std::string_view setting, std::string_view problem);

/// A library message with every setting it names in parentheses written as its flag:
/// "(CompileOptions::max_states)" as "(--max-states)", "(AbstractionSettings::action_variables =
/// linked)" as "(--action-variables linked)". Settings without a flag stay as they are.
std::string with_flag_names(std::string message);

}  // namespace rmdp::cli
