#pragma once
// The abstraction flags shared by the subcommands that abstract a task (abstract, learn):
// --abstract-types, --leave-out, --semantics, --substitution, --action-variables, --explore-by,
// --explore-all, --explore-except.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::cli {

struct AbstractionOptions {
  std::vector<std::string> abstract_types;
  bool abstract_types_given = false;
  std::vector<std::string> leave_out;
  std::vector<std::string> explore_by;
  bool explore_all = false;
  std::vector<std::string> explore_except;  ///< "PREDICATE:ACTION" each
  std::string semantics = "variant";
  std::string substitution = "plain";
  std::string action_variables = "fresh";
};

/// Adds the flags to `command`, bound to `options`.
void add_abstraction_options(CLI::App& command, AbstractionOptions& options);
/// The settings the flags ask for. The names of the semantics, substitution and action variables
/// are checked when the flags are parsed (a name that slipped past throws std::invalid_argument).
/// A bad type or predicate is found when the settings are resolved against the task: that
/// SettingsError names its AbstractionSettings field, which setting_flags.cpp maps to the flag.
abstraction::AbstractionSettings settings_of(const AbstractionOptions& options);

}  // namespace rmdp::cli
