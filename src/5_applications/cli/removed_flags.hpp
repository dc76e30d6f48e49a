#pragma once
// Flags that the program had and no longer has, refused with the name that replaced them, so that
// a command line or a script written for the old name fails with what to write instead instead of
// CLI11's "The following argument was not expected".

#include <string>

#include <CLI/CLI.hpp>

namespace rmdp::cli {

/// A command line that uses a removed flag: "--export was renamed -o/--output". A usage error
/// (exit 2); the program prefixes its name ("rmdp: error: ").
class RemovedFlagError : public CLI::ParseError {
 public:
  RemovedFlagError(const std::string& old_name, const std::string& new_name);
};

/// Adds `old_name` ("--export") to `command` as a hidden option that takes an optional value and
/// throws RemovedFlagError naming `new_name` ("-o/--output") as soon as it is parsed, before any
/// missing required flag is reported.
void add_removed_flag(CLI::App& command, const std::string& old_name, const std::string& new_name);

/// The exit status of a failed parse, after printing its message: 0 for --help and --version
/// (printed to stdout by CLI11), 2 for every usage error (stderr): a removed flag as
/// "PROGRAM: error: --out was renamed -o/--output", the others as CLI11 words them followed by
/// "Run with --help for more information.".
int exit_of_parse_error(CLI::App& app, const CLI::ParseError& error, const std::string& program);

}  // namespace rmdp::cli
