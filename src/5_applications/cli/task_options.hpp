#pragma once
// Options shared by the subcommands that compile a task: FILE, --task name=value (repeatable),
// --time-limit SECONDS, --memory-limit MB; and the load + compile step they all start with.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::cli {

/// --time-limit, --memory-limit and --max-states: the limits of loading and compiling a task.
struct CompileLimitOptions {
  double time_limit_seconds = 5.0;
  double memory_limit_mb = 4096.0;  ///< of the confined load + compile
  std::uint64_t max_states = domain::CompileOptions{}.max_states;  ///< of the breadth-first search
};

struct TaskOptions : CompileLimitOptions {
  std::string file;
  std::vector<std::string> task;  ///< "name=value", in command-line order
};

/// Adds --time-limit, --memory-limit and --max-states to `command`, bound to `options`.
void add_compile_limit_options(CLI::App& command, CompileLimitOptions& options);

/// The compile options and the confined child's settings those flags give.
domain::CompileOptions compile_options_of(const CompileLimitOptions& options);
domain::ConfinedCompileSettings confinement_of(const CompileLimitOptions& options);

/// Parses a --task value "name=value" (throws rmdp::Error naming the flag when the '=', the name or
/// the value is missing).
std::pair<std::string, std::string> parse_task_flag(const std::string& flag);

/// How an error in a --task assignment reads on the command line: "--task NAME=VALUE: PROBLEM".
std::string task_flag_message(const domain::TaskParameterError& error);

/// Adds FILE (positional, required), --task and the compile limits to `command`, bound to
/// `options`.
/// A --task value without '=' is a usage error (exit 2), reported by CLI11.
void add_task_options(CLI::App& command, TaskOptions& options);

/// A checked domain and its compiled task, with the time each step took.
struct LoadedTask {
  domain::Domain domain;
  domain::CompiledTask task;
  double load_seconds = 0.0;     ///< parse + check
  double compile_seconds = 0.0;  ///< compile (breadth-first search through Prolog)
};

/// domain::load_task(options.file) with the --task assignments and the compile limits, confined
/// under --memory-limit. Throws whatever the library throws (rmdp::Error and subclasses).
LoadedTask load_and_compile(const TaskOptions& options);

}  // namespace rmdp::cli
