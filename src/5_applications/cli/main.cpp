// The `rmdp` program: one CLI11 subcommand per task, each in its own <name>_command.cpp.

#include <malloc.h>

#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/version.hpp"

namespace rmdp::cli {
std::vector<std::string>& command_line() {
  static std::vector<std::string> words;
  return words;
}

namespace {
/// "rmdp 0.2.0 (git 1a2b3c4d5e6f)", "-dirty" after the commit when the tree had changes, "(git
/// unknown)" when not built from git: enough to find the source again.
std::string version_line() {
  const std::string commit = git_commit();
  const std::string shown =
      commit == "unknown" ? commit : commit.substr(0, 12) + (git_tree_dirty() ? "-dirty" : "");
  return std::string("rmdp ") + version() + " (git " + shown + ")";
}
}  // namespace
}  // namespace rmdp::cli

int main(int argc, char** argv) {
  using namespace rmdp::cli;
  // Each exact evaluation (Eigen's SparseLU, tens of thousands in a study) allocates and frees
  // large work arrays. With glibc's defaults these are mmap-ed or trimmed back with madvise on
  // every free, and in a multi-threaded process each madvise is a TLB shoot-down on all cores:
  // measured on the 2-core VM of docs/performance.md, 8 s of system time out of 33 s of wall
  // time. Keeping freed memory in the process removes it; the peak stays tens of MB.
  ::mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  ::mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  command_line().assign(argv, argv + argc);
  try {
    CLI::App app{"rmdp: reinforcement learning over relational MDPs", "rmdp"};
    app.set_version_flag("-V,--version", version_line(), "Print the version and exit");
    app.require_subcommand(0, 1);
    app.footer("Run `rmdp COMMAND --help` for the options of a command. See docs/cli.md.");

    const std::vector<Command> commands{
        add_check_command(app),  add_compile_command(app),   add_abstract_command(app),
        add_learn_command(app),  add_show_command(app),      add_run_command(app),
        add_report_command(app), add_translate_command(app),
    };

    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return exit_of_parse_error(app, e, "rmdp");
    }
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    // `rmdp` alone: what it can do, as `rmdp --help` says it.
    std::cout << app.help() << std::flush;
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}
