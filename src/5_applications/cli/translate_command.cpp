// `rmdp translate FILE [--problem PROBLEM.pddl] [--discount G] [--horizon H] [--sidecar F.toml]
// -o OUT.rmdp`: a PPDDL domain written as the equivalent .rmdp domain, or a .rmdp domain
// normalised (includes inline, fixed layout), written atomically.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"
#include "rmdp/2_front_end/dsl/printer.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

struct TranslateOptions {
  std::string file;
  PpddlOptions ppddl;
  std::string output;
};

/// The comment the translation starts with: where it came from, so that a reader of the .rmdp
/// file finds the sources (the PPDDL lowering's decisions are in docs/ppddl.md).
std::string header(const TranslateOptions& options, const domain::PpddlInputs& inputs) {
  std::string out = "// Translated by `rmdp translate` from " + options.file;
  if (!inputs.problem_file.empty()) out += " and " + inputs.problem_file;
  out += ".\n";
  if (domain::is_ppddl_file(options.file))
    out += "// The PPDDL lowering is described in docs/ppddl.md.\n";
  return out + "\n";
}

int run_translate(const TranslateOptions& options) {
  try {
    check_input_file_flag("FILE", options.file);
    check_output_file_flag("--output", options.output);
    const domain::PpddlInputs inputs = ppddl_inputs_of(options.ppddl, options.file);
    const dsl::ast::File tree = domain::read_domain_file(options.file, inputs);
    const std::string text = header(options, inputs) + dsl::print(tree);
    write_file_atomically(options.output, [&](std::ostream& out) { out << text; });
    std::cout << "wrote " << options.output << ": " << tree.items.size() << " items" << std::endl;
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_translate_command(CLI::App& parent) {
  auto options = std::make_shared<TranslateOptions>();
  CLI::App* app = parent.add_subcommand(
      "translate",
      "Write a PPDDL domain (and problem) as the equivalent .rmdp domain, or normalise a .rmdp "
      "file");
  app->add_option("FILE", options->file, "Domain file (.pddl, .ppddl, or .rmdp)")
      ->type_name("PATH")
      ->required();
  add_ppddl_options(*app, options->ppddl);
  app->add_option("-o,--output", options->output,
                  "Write the .rmdp text to this file; written atomically: an existing file is "
                  "replaced only on success")
      ->type_name("OUT.rmdp")
      ->required()
      ->check(non_empty_path());
  app->footer(
      "Exit status: 0 when the file was written, 1 on an error in the input or while writing (no "
      "file is left behind), 2 on a bad command line. The output is not checked: `rmdp check "
      "OUT.rmdp` does.");
  return Command{app, [options] { return run_translate(*options); }};
}

}  // namespace rmdp::cli
