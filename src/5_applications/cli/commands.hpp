#pragma once
// Subcommands of the `rmdp` program. Each add_*_command registers one CLI11 subcommand (its
// options bound to storage the returned Command owns) and returns how to run it once parsed.
// To add a subcommand: write <name>_command.cpp with an add_<name>_command, declare it here,
// list it in main.cpp and in src/5_applications/cli/CMakeLists.txt.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rmdp::cli {

/// Exit codes of the program (documented in docs/cli.md).
enum ExitCode : int {
  exit_ok = 0,
  exit_error = 1,
  exit_usage = 2,
  exit_waiting = 3,        ///< rmdp run: runs wait for other shards' runs
  exit_interrupted = 130,  ///< 128 + SIGINT
  exit_terminated = 143,   ///< 128 + SIGTERM
};

/// The program's arguments as given (argv), recorded by main for the commands that write them
/// down with their results.
std::vector<std::string>& command_line();

struct Command {
  CLI::App* app = nullptr;   ///< the subcommand, owned by the parent CLI::App
  std::function<int()> run;  ///< runs it after a successful parse; returns the exit code
};

Command add_check_command(CLI::App& parent);
Command add_compile_command(CLI::App& parent);
Command add_abstract_command(CLI::App& parent);
Command add_learn_command(CLI::App& parent);
Command add_show_command(CLI::App& parent);
Command add_run_command(CLI::App& parent);
Command add_report_command(CLI::App& parent);
Command add_translate_command(CLI::App& parent);

}  // namespace rmdp::cli
