#include "task_options.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>

#include "flag_checks.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/load_task.hpp"
#include "shipped_data.hpp"
#include "sidecar.hpp"

namespace rmdp::cli {

std::pair<std::string, std::string> parse_task_flag(const std::string& flag) {
  const auto eq = flag.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == flag.size())
    throw Error("--task " + flag + ": expected name=value (e.g. --task goal=c81)");
  return {flag.substr(0, eq), flag.substr(eq + 1)};
}

std::string task_flag_message(const domain::TaskParameterError& error) {
  return "--task " + error.parameter() + "=" + error.value() + ": " + error.problem();
}

void add_task_options(CLI::App& command, TaskOptions& options, bool discount_flag) {
  command.add_option("FILE", options.file, "Domain file (.rmdp, or PPDDL: .pddl, .ppddl)")
      ->type_name("PATH")
      ->required();
  command
      .add_option("-t,--task", options.task,
                  "Set a task parameter declared with `parameter NAME : TYPE = DEFAULT;` "
                  "(repeatable; the last assignment of a name wins)")
      ->type_name("NAME=VALUE")
      ->take_all()
      ->allow_extra_args(false)
      ->check(
          [](const std::string& flag) -> std::string {
            try {
              (void)parse_task_flag(flag);
              return {};
            } catch (const rmdp::Error& e) {
              // CLI11 prefixes "--task: "; drop our own "--task " before the value.
              std::string_view message = e.what();
              if (message.starts_with("--task ")) message.remove_prefix(7);
              return std::string(message);
            }
          },
          "");
  add_compile_limit_options(command, options);
  add_ppddl_options(command, options, discount_flag);
  // A shipped domain may be named by its short name (shipped_data.hpp).
  command.get_option("FILE")
      ->description(
          "Domain file (.rmdp, or PPDDL: .pddl, .ppddl), or the name of a domain shipped with "
          "rmdp (navigation)")
      ->transform(
          [](const std::string& file) { return resolve_shipped(file, ShippedKind::domain); }, "",
          "");
}

void add_ppddl_options(CLI::App& command, PpddlOptions& options, bool discount_flag) {
  command
      .add_option("--problem", options.problem,
                  "PPDDL problem file of a PPDDL FILE (default: FILE holds the problem too)")
      ->type_name("PROBLEM.pddl")
      ->check(non_empty_path());
  command
      .add_option("--problem-name", options.problem_name,
                  "Which problem, (define (problem NAME) ...), of a problem file that holds "
                  "several (default: its only one)")
      ->type_name("NAME");
  if (discount_flag)
    command
        .add_option("--discount", options.discount,
                    "Discount γ in [0, 1) of a PPDDL task (default: the sidecar's, else 0.95)")
        ->type_name("GAMMA")
        ->check(real_in(0.0, 1.0, End::closed, End::open));
  command
      .add_option("--horizon", options.horizon,
                  "Horizon H of a PPDDL task (default: the sidecar's, else 100)")
      ->type_name("H")
      ->check(count_in(1, 1'000'000'000));
  command
      .add_option("--sidecar", options.sidecar,
                  "TOML file giving a PPDDL task's `discount` and `horizon` (flags override it)")
      ->type_name("FILE.toml")
      ->check(non_empty_path());
}

void add_compile_limit_options(CLI::App& command, CompileLimitOptions& options) {
  command
      .add_option("--time-limit", options.time_limit_seconds,
                  "Wall-clock limit of each Prolog query during compilation, in seconds")
      ->type_name("SECONDS")
      ->capture_default_str()
      ->check(real_in(0.001, 86400.0));
  command
      .add_option("--memory-limit", options.memory_limit_mb,
                  "Memory budget of loading and compiling the domain (a confined process), in MiB")
      ->type_name("MB")
      ->capture_default_str()
      ->check(real_in(64.0, 1e7));
  command
      .add_option("--max-states", options.max_states,
                  "Most states the compilation may reach; it stops with an error and an estimate "
                  "of the memory that more would need")
      ->type_name("N")
      ->capture_default_str()
      ->check(count_in(1, 1'000'000'000));
  command
      .add_option("--compile-threads", options.compile_threads,
                  "Threads compiling the domain at once, each with a Prolog engine of its own (0: "
                  "one per core); the model is the same for any number")
      ->type_name("N")
      ->capture_default_str()
      ->check(count_in(0, 1024));
}

domain::CompileOptions compile_options_of(const CompileLimitOptions& options) {
  domain::CompileOptions compile;
  compile.time_limit = std::chrono::milliseconds(
      static_cast<std::chrono::milliseconds::rep>(std::ceil(options.time_limit_seconds * 1000.0)));
  // The search's own estimate stops it, naming the estimate, before the operating system would.
  compile.memory_budget = confinement_of(options).confinement.memory_limit_bytes;
  compile.max_states = static_cast<std::size_t>(options.max_states);
  compile.threads = static_cast<std::size_t>(options.compile_threads);
  return compile;
}

domain::ConfinedCompileSettings confinement_of(const CompileLimitOptions& options) {
  domain::ConfinedCompileSettings confined;
  confined.confinement.memory_limit_bytes =
      static_cast<std::size_t>(options.memory_limit_mb * 1024.0 * 1024.0);
  return confined;
}

domain::PpddlInputs ppddl_inputs_of(const PpddlOptions& options, const std::string& file) {
  domain::PpddlInputs inputs;
  if (!options.sidecar.empty()) {
    if (!domain::is_ppddl_file(file))
      throw Error("--sidecar: is only for a PPDDL domain (.pddl, .ppddl), not " + file);
    check_input_file_flag("--sidecar", options.sidecar);
    const Sidecar sidecar = read_sidecar(options.sidecar);
    inputs.discount = sidecar.discount;
    inputs.horizon = sidecar.horizon;
  }
  inputs.problem_file = options.problem;
  inputs.problem_name = options.problem_name;
  if (options.discount) inputs.discount = options.discount;
  if (options.horizon) inputs.horizon = options.horizon;
  if (!inputs.problem_file.empty() && domain::is_ppddl_file(file))
    check_input_file_flag("--problem", inputs.problem_file);
  return inputs;
}

LoadedTask load_and_compile(const TaskOptions& options) {
  require_shipped_or_existing("FILE", options.file, ShippedKind::domain);
  domain::TaskSettings settings;
  settings.parameters.reserve(options.task.size());
  for (const std::string& flag : options.task) settings.parameters.push_back(parse_task_flag(flag));
  settings.compile = compile_options_of(options);
  settings.confinement = confinement_of(options);
  settings.ppddl = ppddl_inputs_of(options, options.file);

  // Progress of a long compilation on a terminal, on one line that the next report overwrites.
  // The compilation runs in the confined child, whose stderr the parent copies to its own; the
  // parent clears the line when the child is done.
  const bool progress = ::isatty(STDERR_FILENO) == 1;
  if (progress) {
    settings.compile.progress = [](const domain::CompileProgress& p) {
      std::fprintf(
          stderr,
          "\rcompiling: %zu states found, %zu expanded, %zu transitions, about %.0f MiB, %.0f s ",
          p.states_found, p.states_expanded, p.transitions,
          static_cast<double>(p.estimated_bytes) / (1024.0 * 1024.0), p.seconds);
      std::fflush(stderr);
    };
  }
  struct EndLine {
    bool clear;
    ~EndLine() {
      if (clear) std::fputs("\r\033[K", stderr);
    }
  } end_line{progress};

  domain::CompiledFile file = domain::load_task(options.file, settings);
  return LoadedTask{std::move(file.domain), std::move(file.task), file.load_seconds,
                    file.compile_seconds};
}

}  // namespace rmdp::cli
