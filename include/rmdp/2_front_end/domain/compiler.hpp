#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/task.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// How far a compilation has got, for a progress display (CompileOptions::progress).
struct CompileProgress {
  std::size_t states_expanded = 0;  ///< states whose successors are known
  std::size_t states_found = 0;     ///< states reached so far (expanded or queued)
  std::size_t transitions = 0;      ///< transitions of the expanded states
  std::uint64_t estimated_bytes =
      0;  ///< memory the search needs once the queued states are expanded
  double seconds = 0.0;
};

/// The memory a compilation needs at its peak: the breadth-first search, the TabularRmdp it builds
/// and the encoded task a confined compile's child sends back (x86-64, glibc), per state, per atom
/// of a state's description (fluent and derived) and per transition. Fitted to the peak resident
/// memory above the start of a process that compiles a domain and then encodes the task as the
/// child does (bench/compile_memory_bench.cpp) over nine domains of 10,000 to 104,838 states, 1.6
/// to 8 transitions and 2 to 15 atoms a state: within -7 % .. +18 % of each, but +43 % for a domain
/// of few transitions and many atoms (PPDDL triangle_tire p03); 16,384 states of 7 atoms and 7
/// transitions: 20.9 MB measured, 21.0 MB by the model. The Prolog engine's own memory (about
/// 11 MiB) and its stacks are not counted.
struct CompileMemoryModel {
  static constexpr std::uint64_t bytes_per_state = 650;
  static constexpr std::uint64_t bytes_per_atom = 30;
  static constexpr std::uint64_t bytes_per_transition = 60;
  static std::uint64_t estimate(std::uint64_t states, std::uint64_t atoms,
                                std::uint64_t transitions) {
    return states * bytes_per_state + atoms * bytes_per_atom + transitions * bytes_per_transition;
  }
};

struct CompileOptions {
  std::chrono::milliseconds time_limit{5000};  ///< per Prolog query
  /// The breadth-first search stops with an error beyond this many states. At about 1.3 KB of a
  /// state with eight atoms and eight transitions at the peak (CompileMemoryModel), 1,000,000
  /// states need about 1.2 GiB; the compiled model then holds 250 to 600 bytes a state.
  std::size_t max_states = 1'000'000;
  /// The search stops with an error, giving the estimate, as soon as the memory it needs
  /// (CompileMemoryModel, counting the transitions the queued states will add at the average
  /// branching so far) exceeds this many bytes; 0 turns the check off.
  std::uint64_t memory_budget = std::uint64_t{4} << 30;
  /// Called during the search about every progress_interval (and not at all when empty), e.g.
  /// to show progress on a terminal. It runs on the compiling thread; an exception it throws
  /// ends the compilation.
  std::function<void(const CompileProgress&)> progress;
  std::chrono::milliseconds progress_interval{1000};
  /// Threads expanding the search's frontier at once, each with a Prolog engine of its own; 0:
  /// one per core (std::thread::hardware_concurrency()). At most kb::kMaxParallelThreads. The
  /// result (states, actions, transitions, their numbering, the first error) is the same for
  /// any number.
  std::size_t threads = 0;
  /// Asked whether to stop (not at all when empty) on the thread that called compile, whatever
  /// the number of threads, between the batches of the breadth-first search: after each batch of
  /// at most 256 states is committed. True ends the compilation with rmdp::Stopped naming the
  /// states expanded and found so far ("a.rmdp: compilation stopped on request after 2048 states
  /// expanded, 4109 found"); an exception it throws ends the compilation too. Confined
  /// (load_task, compile_file_confined), the calling process asks it instead, every 100 ms, and
  /// kills the child on true.
  std::function<bool()> stop;
};

/// What the compilation did, for `rmdp check` and the benchmark.
struct CompileStatistics {
  std::size_t states = 0;
  std::size_t ground_actions = 0;
  std::size_t pairs = 0;
  std::size_t transitions = 0;
  std::size_t constraint_checks = 0;  ///< states x constraints
  double seconds = 0.0;
};

/// A domain compiled for one task (model::Task), with what the compilation did.
struct CompiledTask : model::Task {
  CompileStatistics statistics;
};

/// Compiles a task of a checked domain into a TabularRmdp (Section 2) by breadth-first search from
/// b0 through the embedded Prolog engine: each state's fluents are asserted, its derived atoms,
/// allowed actions, outcomes, reward, goal test and constraint violations are read back in one
/// query, and identical outcomes are merged. Prolog is used only here, never while learning.
/// `task` must be the assignment `domain` was checked with (check(file, task)) as far as number and
/// count parameters go. Throws TaskParameterError for a bad task assignment (unknown parameter, a
/// value that is not a constant of its type, not a number or count, or another number or count
/// than the domain was checked with); DomainError (outcome probabilities not summing to 1, a
/// violated constraint with the state, an ill-typed computed atom, an empty state space) or
/// kb::Error (Prolog syntax, sandbox, time or stack limit), each naming file and line; rmdp::Error
/// at the domain's place for max_states, memory_budget, or memory running out (std::bad_alloc);
/// rmdp::Stopped when options.stop asked to stop.
CompiledTask compile(const Domain& domain, const TaskAssignment& task = {},
                     const CompileOptions& options = {});

}  // namespace rmdp::domain
