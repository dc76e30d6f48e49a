// `rmdp compile FILE [--task NAME=VALUE ...] [--time-limit SECONDS] -o MODEL.json`: compile a task
// and export the tabular model as JSON (docs/model-json.md), written atomically.

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "model_json.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

struct CompileCommandOptions {
  TaskOptions task;
  std::string output;
};

int run_compile(const CompileCommandOptions& options) {
  try {
    check_output_file_flag("--output", options.output);  // before the (slow) compilation
    const LoadedTask loaded = load_and_compile(options.task);
    write_file_atomically(options.output,
                          [&](std::ostream& out) { write_model_json(out, loaded.task); });
    const model::TabularRmdp& model = loaded.task.model;
    std::cout << "wrote " << options.output << ": " << model.num_states() << " states, "
              << model.num_actions() << " ground actions, " << model.num_pairs() << " (s,a) pairs, "
              << model.num_transitions() << " transitions" << std::endl;
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_compile_command(CLI::App& parent) {
  auto options = std::make_shared<CompileCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "compile", "Compile a domain for one task and export the tabular model as JSON");
  add_task_options(*app, options->task);
  app->add_option(
         "-o,--output", options->output,
         "Write the model to this JSON file (format rmdp-model, docs/model-json.md); written "
         "atomically: an existing file is replaced only on success")
      ->type_name("MODEL.json")
      ->required()
      ->check(non_empty_path());
  add_removed_flag(*app, "--export", "-o/--output");
  app->footer(
      "Exit status: 0 when the model was written, 1 on an error in the domain, the task or while "
      "writing (no file is left behind), 2 on a bad command line.");
  return Command{app, [options] { return run_compile(*options); }};
}

}  // namespace rmdp::cli
