#include "task_options.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>

#include "flag_checks.hpp"
#include "rmdp/core/error.hpp"

namespace rmdp::cli {

void add_task_options(CLI::App& command, TaskOptions& options) {
  command.add_option("FILE", options.file, "Domain file (.rmdp)")->type_name("PATH")->required();
  command
      .add_option("--task", options.task,
                  "Set a task parameter declared with `parameter NAME : TYPE = DEFAULT;` "
                  "(repeatable; the last assignment of a name wins)")
      ->type_name("NAME=VALUE")
      ->take_all()
      ->allow_extra_args(false)
      ->check(
          [](const std::string& flag) -> std::string {
            try {
              (void)domain::parse_task_flag(flag);
              return {};
            } catch (const rmdp::Error& e) {
              // CLI11 prefixes "--task: "; drop the library's own "--task " before the value.
              std::string_view message = e.what();
              if (message.starts_with("--task ")) message.remove_prefix(7);
              return std::string(message);
            }
          },
          "");
  command
      .add_option("--time-limit", options.time_limit_seconds,
                  "Wall-clock limit of each Prolog query during compilation, in seconds")
      ->type_name("SECONDS")
      ->capture_default_str()
      ->check(real_in(0.001, 1e6));
}

LoadedTask load_and_compile(const TaskOptions& options) {
  using Clock = std::chrono::steady_clock;
  domain::TaskAssignment assignment;
  assignment.reserve(options.task.size());
  for (const std::string& flag : options.task) assignment.push_back(domain::parse_task_flag(flag));

  domain::CompileOptions compile_options;
  compile_options.time_limit = std::chrono::milliseconds(
      static_cast<std::chrono::milliseconds::rep>(std::ceil(options.time_limit_seconds * 1000.0)));

  // Progress of a long compilation on a terminal, on one line that the next report overwrites.
  bool reported = false;
  if (::isatty(STDERR_FILENO) == 1) {
    compile_options.progress = [&reported](const domain::CompileProgress& p) {
      std::fprintf(
          stderr,
          "\rcompiling: %zu states found, %zu expanded, %zu transitions, about %.0f MiB, %.0f s ",
          p.states_found, p.states_expanded, p.transitions,
          static_cast<double>(p.estimated_bytes) / (1024.0 * 1024.0), p.seconds);
      std::fflush(stderr);
      reported = true;
    };
  }
  struct EndLine {
    const bool& reported;
    ~EndLine() {
      if (reported) std::fputc('\n', stderr);
    }
  } end_line{reported};

  const auto start = Clock::now();
  domain::Domain checked = domain::load_domain(options.file);
  const auto loaded = Clock::now();
  domain::CompiledTask task = domain::compile(checked, assignment, compile_options);
  const auto compiled = Clock::now();

  return LoadedTask{std::move(checked), std::move(task),
                    std::chrono::duration<double>(loaded - start).count(),
                    std::chrono::duration<double>(compiled - loaded).count()};
}

}  // namespace rmdp::cli
