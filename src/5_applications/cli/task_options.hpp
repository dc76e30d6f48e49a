#pragma once
// Options shared by the subcommands that compile a task: FILE, --task name=value (repeatable),
// --time-limit SECONDS, --memory-limit MB, and for a PPDDL FILE --problem, --discount, --horizon
// and --sidecar; and the load + compile step they all start with.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"

namespace rmdp::cli {

/// --time-limit, --memory-limit, --max-states and --compile-threads: the limits of loading and
/// compiling a task, and the threads compiling it.
struct CompileLimitOptions {
  double time_limit_seconds = 5.0;
  double memory_limit_mb = 4096.0;  ///< of the confined load + compile
  std::uint64_t max_states = domain::CompileOptions{}.max_states;  ///< of the breadth-first search
  std::uint64_t compile_threads = domain::CompileOptions{}.threads;  ///< 0: one per core
};

/// --problem, --discount, --horizon and --sidecar: what a PPDDL domain file needs beside itself.
struct PpddlOptions {
  std::string problem;                 ///< --problem: a PPDDL problem file
  std::string problem_name;            ///< --problem-name: which problem of that file
  std::optional<double> discount;      ///< --discount (a PPDDL task's)
  std::optional<std::size_t> horizon;  ///< --horizon (a PPDDL task's)
  std::string sidecar;                 ///< --sidecar: a TOML file with `discount` and `horizon`
};

struct TaskOptions : CompileLimitOptions, PpddlOptions {
  std::string file;
  std::vector<std::string> task;  ///< "name=value", in command-line order
};

/// Adds --problem, --problem-name, --horizon, --sidecar and, with `discount_flag`, --discount to
/// `command`.
void add_ppddl_options(CLI::App& command, PpddlOptions& options, bool discount_flag = true);

/// The PPDDL inputs of the flags for the domain file `file`: the sidecar's values (read here),
/// then --problem, --discount and --horizon over them. Throws rmdp::Error naming --sidecar and the
/// file for a sidecar that cannot be read, holds a key other than `discount` and `horizon`, a
/// value of the wrong type or out of range, or is given with a .rmdp file, and naming --problem
/// for a problem file of a PPDDL domain that cannot be read. The other inputs are checked by the
/// library, whose errors name their flags (setting_flags.cpp).
domain::PpddlInputs ppddl_inputs_of(const PpddlOptions& options, const std::string& file);

/// Adds --time-limit, --memory-limit, --max-states and --compile-threads to `command`, bound to
/// `options`.
void add_compile_limit_options(CLI::App& command, CompileLimitOptions& options);

/// The compile options and the confined child's settings those flags give.
domain::CompileOptions compile_options_of(const CompileLimitOptions& options);
domain::ConfinedCompileSettings confinement_of(const CompileLimitOptions& options);

/// Parses a --task value "name=value" (throws rmdp::Error naming the flag when the '=', the name or
/// the value is missing).
std::pair<std::string, std::string> parse_task_flag(const std::string& flag);

/// How an error in a --task assignment reads on the command line: "--task NAME=VALUE: PROBLEM".
std::string task_flag_message(const domain::TaskParameterError& error);

/// Adds FILE (positional, required), --task, the compile limits, --problem, --horizon, --sidecar
/// and, with `discount_flag`, --discount to `command`, bound to `options`. A command with a
/// --discount of its own (learn) passes false and copies its value into options.discount for a
/// PPDDL FILE. A --task value without '=' is a usage error (exit 2), reported by CLI11.
void add_task_options(CLI::App& command, TaskOptions& options, bool discount_flag = true);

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
