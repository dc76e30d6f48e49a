#include "removed_flags.hpp"

#include <iostream>

namespace rmdp::cli {

RemovedFlagError::RemovedFlagError(const std::string& old_name, const std::string& new_name)
    : CLI::ParseError("RemovedFlagError", old_name + " was renamed " + new_name,
                      CLI::ExitCodes::ExtrasError) {}

void add_removed_flag(CLI::App& command, const std::string& old_name, const std::string& new_name) {
  command
      .add_option(
          old_name,
          [old_name, new_name](const CLI::results_t&) -> bool {
            throw RemovedFlagError(old_name, new_name);
          },
          "")
      ->expected(0, 1)
      ->allow_extra_args(false)
      ->trigger_on_parse()
      ->group("");  // not listed by --help
}

int exit_of_parse_error(CLI::App& app, const CLI::ParseError& error, const std::string& program) {
  if (dynamic_cast<const RemovedFlagError*>(&error) != nullptr) {
    std::cerr << program << ": error: " << error.what() << std::endl;
    return 2;
  }
  return app.exit(error) == 0 ? 0 : 2;
}

}  // namespace rmdp::cli
