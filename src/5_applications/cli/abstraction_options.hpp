#pragma once
// The abstraction flags shared by the subcommands that abstract a task (abstract, learn):
// --abstract-types, --leave-out, --semantics, --substitution, --action-variables, --explore-by.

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
  std::string semantics = "variant";
  std::string substitution = "plain";
  std::string action_variables = "fresh";
};

/// Adds the flags to `command`, bound to `options`.
void add_abstraction_options(CLI::App& command, AbstractionOptions& options);
/// The settings the flags ask for (throws AbstractionError on a bad semantics or substitution).
abstraction::AbstractionSettings settings_of(const AbstractionOptions& options);
/// Prints an AbstractionError (call inside its catch block) as `rmdp: error: --FLAG: message`,
/// naming the flag the bad value came from.
void report_abstraction_error(const abstraction::AbstractionError& error, std::ostream& err);

}  // namespace rmdp::cli
