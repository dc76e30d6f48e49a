// rmdp::kb — an embedded, sandboxed SWI-Prolog engine for knowledge bases.
//
// The kb headers include no SWI-Prolog header: every Prolog handle is
// hidden behind opaque integers (Symbol) or types that are only declared
// here and defined in src/2_front_end/kb.  This header includes the rest of
// the engine's interface: errors, values, symbols, options, prepared and
// state queries.
//
// Threading: the engine is bound to the thread that created it (Prolog's
// "main" engine) and, inside parallel(), to its workers' threads, each
// with a Prolog engine of its own.  Every member function checks this and
// throws std::logic_error when called from any other thread (calling the
// Prolog C API from a thread without a Prolog engine would crash).  The
// members that change the program (consult, unload, declare_dynamic,
// declare_thread_local) and parallel() itself run only on the creating
// thread, outside parallel().
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/2_front_end/kb/error.hpp"
#include "rmdp/2_front_end/kb/options.hpp"
#include "rmdp/2_front_end/kb/prepared_query.hpp"
#include "rmdp/2_front_end/kb/state_query.hpp"
#include "rmdp/2_front_end/kb/symbol.hpp"
#include "rmdp/2_front_end/kb/value.hpp"

namespace rmdp::kb {

namespace detail {
struct EngineImpl;  // the Prolog side of the engine (src/2_front_end/kb)
}  // namespace detail

// One chunk of Prolog text with its origin.  For a block that starts at
// line L of a .rmdp file, pass first_line = L: reported lines are lines of
// that file.
struct Source {
  std::string_view text;
  std::string_view name;
  int first_line = 1;
};

// The most threads Engine::parallel runs at once.
inline constexpr std::size_t kMaxParallelThreads = 1024;

class Engine {
 public:
  // The process-wide engine; initialised with default options on first use.
  static Engine& instance();
  // Initialise explicitly (must be the first use; throws std::logic_error
  // if the engine already exists).
  static Engine& initialise(const EngineOptions& options);
  // True once SWI-Prolog has been initialised in this process (by us or by
  // the host program); a process must not fork work that starts its own then.
  [[nodiscard]] static bool prolog_initialised() noexcept;

  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  ~Engine();

  [[nodiscard]] const EngineOptions& options() const noexcept;

  // Read, sandbox-check and add the clauses of `sources` to `module`
  // (created on first use, e.g. "kb_<domain>").  All-or-nothing: on any
  // error nothing is added and ConsultError lists every problem found.
  // Returns warnings (e.g. singleton variables).  Goal directives run after
  // all clauses are added, under the limits of `opts`.
  std::vector<Diagnostic> consult(std::string_view module, std::span<const Source> sources,
                                  const QueryOptions& opts = {});
  std::vector<Diagnostic> consult(std::string_view module, std::string_view text,
                                  std::string_view source_name, int first_line = 1,
                                  const QueryOptions& opts = {});

  // Declare predicates ("at/1") dynamic, e.g. fluents, before consulting
  // rules that use them.
  void declare_dynamic(std::string_view module, const std::vector<std::string>& indicators);
  // Like declare_dynamic, but thread-local: each thread sees only the
  // clauses it asserted itself (StateQuery's fluents, so that workers can
  // evaluate different states at once).  A knowledge base cannot define
  // clauses of a thread-local predicate (ConsultError), and a predicate
  // keeps its kind: declaring a dynamic one thread-local, or the other way
  // round, is an Error (usage).  unload() empties thread-local predicates
  // but they stay declared.
  void declare_thread_local(std::string_view module, const std::vector<std::string>& indicators);

  // Remove all predicates of a knowledge-base module.
  void unload(std::string_view module);

  // Parse, check and run a goal given as text; all solutions.
  Solutions query_all(std::string_view module, std::string_view goal,
                      const QueryOptions& opts = {});
  // True if the goal has at least one solution.
  bool succeeds(std::string_view module, std::string_view goal, const QueryOptions& opts = {});

  // Parse and check once, run many times.  `parameters` name variables of
  // the goal that are bound by the caller on each run.
  PreparedQuery prepare(std::string_view module, std::string_view goal,
                        std::vector<std::string> parameters = {});

  // Fast assert/derive/retract cycles over a state's fluents.
  StateQuery state_query(std::string_view module, const std::vector<std::string>& fluents,
                         const std::vector<std::string>& derived);

  // Intern a symbol (Prolog atom, UTF-8).
  Symbol symbol(std::string_view name);
  // Name of a symbol (UTF-8).  The reference stays valid while the engine lives.
  const std::string& name(Symbol s);
  // Render a ground atom as text, e.g. "at(c17)".
  std::string to_string(const GroundAtom& atom);

  // Runs body(worker) for worker in [0, threads) on `threads` threads at
  // once, each with a Prolog engine of its own attached (worker 0 runs on
  // the calling thread).  Inside body, the members of this Engine
  // (prepare, state_query, query_all, symbol, name, ...) may be called from
  // that thread, and objects they make (PreparedQuery, StateQuery) are
  // bound to it (std::logic_error elsewhere).  Every query there runs under
  // the same sandbox and QueryOptions limits (time limit per query per
  // thread, stack limits per thread) as on the creating thread.  Returns
  // when every body has returned; if bodies throw, rethrows the exception
  // of the lowest worker.  threads == 1 runs body(0) on the calling thread.
  // Not reentrant (std::logic_error for parallel() inside body); threads
  // outside [1, kMaxParallelThreads] is std::invalid_argument; a thread or
  // Prolog engine that cannot be created throws (std::system_error,
  // std::runtime_error) after the workers that did start have returned.
  // Symbols are process-wide: one made on any thread is valid on all.
  // The workers' threads and Prolog engines are kept from one call to the
  // next (made on first use, ended with the engine): worker w runs on the
  // same thread in every call, so objects it made stay usable by worker w
  // in later calls.
  void parallel(std::size_t threads, const std::function<void(std::size_t worker)>& body);

 private:
  explicit Engine(const EngineOptions& options);
  std::unique_ptr<detail::EngineImpl> impl_;
};

}  // namespace rmdp::kb
