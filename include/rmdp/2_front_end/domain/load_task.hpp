#pragma once
// One call from a domain file to a compiled task: load_domain + compile, confined in a child
// process by default (confined_compile.hpp) or in this process. The defaults are the rmdp
// commands': a 5 s limit per Prolog query, at most 1,000,000 states, a 4 GiB memory budget.

#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"

namespace rmdp::domain {

/// How load_task loads and compiles a task of a domain file.
struct TaskSettings {
  /// Values of the domain's parameters (`parameter goal : cell = c4;`), in the order given; the
  /// last value of a name wins, a parameter not given keeps its default.
  TaskAssignment parameters;
  /// For a PPDDL domain file (.pddl, .ppddl): its problem file, discount and horizon. Any of them
  /// set for a .rmdp file is an error (domain_file.hpp).
  PpddlInputs ppddl;
  /// The limits of the compilation (per-query time limit, max_states, memory_budget), its
  /// progress callback and its stop callback. Confined, the progress callback runs in the child
  /// process: it may print (the child's output is copied to the caller's stderr) but what it
  /// changes stays in the child; the stop callback runs in this process, every 100 ms while the
  /// child works (CompileOptions::stop).
  CompileOptions compile;
  /// Load and compile in a confined child process (the default: the domain's Prolog code may not
  /// run programs, create processes, open sockets or write files). false runs both in this process,
  /// for a trusted domain, or once this process has started SWI-Prolog.
  bool confined = true;
  /// The child's memory and wall-clock limits and its Prolog engine's options (confined only).
  /// Keep confinement.memory_limit_bytes and compile.memory_budget alike: the search's estimate
  /// then stops it with a clear message before the operating system's limit would.
  ConfinedCompileSettings confinement;
};

/// Throws rmdp::SettingsError naming the first setting load_task cannot use
/// ("CompileOptions::time_limit must be positive, got 0 ms"): compile.time_limit and
/// compile.progress_interval positive, compile.max_states at least 1; confined only,
/// confinement.confinement.memory_limit_bytes at least 64 MiB and its wall_clock_limit positive.
void validate(const TaskSettings& settings);

/// The domain file at `path` loaded, checked and compiled for the task `settings.parameters`
/// gives, a PPDDL file lowered with `settings.ppddl`. Throws SettingsError (validate, and
/// validate(settings.ppddl, path)) before reading the file; then what load_domain and
/// compile throw, with the same types and messages confined or not (dsl::SyntaxError,
/// DomainError, kb::Error, TaskParameterError, rmdp::Error for a file that cannot be read or a
/// limit of `settings.compile`); confined, also confinement::Error when the child crashed or went
/// past a limit of `settings.confinement`, and std::logic_error when this process has started
/// SWI-Prolog; rmdp::Stopped, confined or not, when settings.compile.stop asked to stop.
/// In-process, the engine is started with settings.confinement.engine unless it runs.
CompiledFile load_task(const std::string& path, const TaskSettings& settings = {});

}  // namespace rmdp::domain
