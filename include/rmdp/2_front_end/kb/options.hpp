// rmdp::kb options: the engine's limits and hooks, and their per-query overrides.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "rmdp/2_front_end/kb/error.hpp"

namespace rmdp::kb {

// Bounds of the limits below; a limit outside them is refused with
// std::invalid_argument naming the setting.
inline constexpr std::chrono::milliseconds kMaxTimeLimit{std::chrono::hours(24)};
inline constexpr std::size_t kMinStackLimit = std::size_t{1} << 20;

struct EngineOptions {
  // Default wall-clock limit for every query and goal directive: more than 0
  // and at most kMaxTimeLimit.  (A QueryOptions::time_limit of 0 turns the
  // limit off for one query.)
  std::chrono::milliseconds time_limit{5000};
  // Default Prolog stack limit (all stacks together), bytes: at least
  // kMinStackLimit and at most the physical memory of the machine.
  std::size_t stack_limit_bytes = std::size_t{512} << 20;
  // The time limit is cooperative: Prolog handles the watchdog's signal
  // between calls, so one long built-in call (X is 7^1000000000, a 10^9-
  // character atom) runs to its end, and code that intercepts every
  // exception can keep going.  When a query is still running
  // `unresponsive_after` past its limit, the watchdog thread calls this
  // handler once for that query, with an error that names the query and its
  // file (and line, for a directive).  The handler runs on the watchdog
  // thread while the query goes on: it must not call the engine, and should
  // not block.  Empty (the default): nothing happens, because a library must
  // never end its host program; a process that compiles untrusted domains
  // on its own (such as a confined child) can report and _exit here.
  std::function<void(const Diagnostic&)> on_unresponsive;
  // Grace period before on_unresponsive is called: more than 0, at most kMaxTimeLimit.
  std::chrono::milliseconds unresponsive_after{1000};
  // argv[0] for PL_initialise (used to find the Prolog home).  Empty: the
  // swipl executable recorded at build time, else "rmdp".
  std::string program;
  // FOR TESTS ONLY: false skips the sandbox check of clauses, directives and
  // queries, to show that the operating-system confinement of a confined
  // compile holds on its own.  Never false for untrusted code.
  bool check_sandbox = true;
};

// Per-query overrides of the EngineOptions limits (checked against the same bounds).
struct QueryOptions {
  std::optional<std::chrono::milliseconds> time_limit;  // 0 ms = no limit for this query
  std::optional<std::size_t> stack_limit_bytes;
  std::size_t max_solutions = std::numeric_limits<std::size_t>::max();
};

// Throw std::invalid_argument, naming the setting, if a limit is out of its
// bounds.  The engine checks EngineOptions when it starts and QueryOptions
// on every call; callers can check settings up front.
void validate(const EngineOptions& options);
void validate(const QueryOptions& options);

}  // namespace rmdp::kb
