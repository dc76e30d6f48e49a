#pragma once
// Loading and compiling a domain file in a confined child process (rmdp/confinement): the domain's
// Prolog code, its includes and the compilation run where the operating system refuses running
// programs, creating processes, network sockets and writing files, under a memory budget and a
// wall-clock limit; the checked domain and the compiled task come back in the binary form of
// task_codec.hpp. Errors keep their type and text: a DomainError, dsl::SyntaxError or kb::Error of
// the child is thrown again in the caller, naming the user's file, line and column.
//
// The caller's process is not restricted. It must not have started SWI-Prolog (the child starts a
// fresh engine; a forked copy of a live engine and its watchdog thread is unsafe): std::logic_error
// otherwise. Use compile() in-process when the domain is trusted or Prolog is already running.

#include <string>
#include <vector>

#include "rmdp/0_base/confinement/confinement.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {

struct ConfinedCompileSettings {
  confinement::Settings confinement;  ///< memory budget and wall-clock limit of load + compile
  /// Options of the child's fresh Prolog engine. Its on_unresponsive is replaced: a query still
  /// running unresponsive_after past its time limit ends the child with that time-limit error.
  kb::EngineOptions engine;
};

/// A domain file loaded, checked and compiled for one task.
struct CompiledFile {
  Domain domain;
  CompiledTask task;
  double load_seconds = 0.0;     ///< parse + check, in the child
  double compile_seconds = 0.0;  ///< compile, in the child
};

/// load_domain(path, ppddl) then compile(domain, task, options), in a confined child process (a
/// PPDDL domain and its problem file are read there too). Throws what
/// those throw, with the same type and message; a kb::Error caused by a refused system call gets a
/// last diagnostic naming the call. Throws confinement::Error, "PATH: error: ..." in terms of
/// `settings.confinement`, when the child crashed or went past a limit, and when the domain's code
/// made a refused system call but the compile went on (Failure::denied). `options.stop` is asked
/// by this process every 100 ms while the child runs (the child gets `options` without it): true
/// kills the child and throws rmdp::Stopped, "PATH: compilation stopped: confined work stopped on
/// request after 1.2 s and was killed".
CompiledFile compile_file_confined(const std::string& path, const TaskAssignment& task = {},
                                   const CompileOptions& options = {},
                                   const ConfinedCompileSettings& settings = {},
                                   const PpddlInputs& ppddl = {});

}  // namespace rmdp::domain
