// The Prolog side of rmdp::kb::Engine: SWI-Prolog's start-up, the handles of
// the runtime (kb_runtime.pl), calls into it and the state every query shares.
#pragma once

#include <SWI-Prolog.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "query_contexts.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "watchdog.hpp"
#include "worker_pool.hpp"

namespace rmdp::kb::detail {

struct SymbolAccess {
  static constexpr Symbol make(std::uintptr_t handle) { return Symbol(handle); }
};

// True while the process-wide Engine exists: prepared and state queries
// outliving it must not touch Prolog.
bool engine_alive() noexcept;
void set_engine_alive(bool alive) noexcept;

struct PrologThread;
// The calling thread's engine state (null: none attached), set by EngineImpl and parallel().
PrologThread* current_thread() noexcept;
void set_current_thread(PrologThread* t) noexcept;

// The engine's state of one thread with a Prolog engine attached: the
// engine's own thread, or a worker of Engine::parallel.
struct EngineImpl;
struct PrologThread {
  EngineImpl* engine = nullptr;
  std::uint64_t serial = 0;            // unique per attachment: what objects are bound to
  Watchdog::Slot* slot = nullptr;      // its time limit
  std::unordered_set<atom_t> adopted;  // atoms known to be in EngineImpl::registered
};

struct EngineImpl {
  EngineOptions options;
  std::thread::id owner;
  PrologThread main_thread;
  std::atomic<bool> in_parallel{false};          // Engine::parallel is running
  std::atomic<std::size_t> parallel_threads{0};  // on that many threads
  std::atomic<std::uint64_t> serials{0};
  std::vector<std::string> argv_storage;  // PL_initialise keeps pointers into argv
  std::vector<char*> argv;

  // cached predicate handles (PL_predicate does a lookup; cache once)
  predicate_t p_consult = nullptr, p_declare = nullptr, p_unload = nullptr, p_text_query = nullptr,
              p_prepare = nullptr, p_run_goal = nullptr, p_prepare_state = nullptr,
              p_eval_state = nullptr, p_shared_fluents = nullptr;
  // cached atoms/functors
  atom_t a_ok = 0, a_error = 0, a_inf = 0, a_aborted = 0;
  functor_t f_src3 = 0, f_ok1 = 0, f_ok2 = 0, f_error1 = 0, f_error5 = 0, f_slash2 = 0;

  // Shared by every thread, under `shared`: workers intern atoms and look up names too.
  mutable std::shared_mutex shared;
  std::unordered_map<std::string, atom_t> module_atoms;       // registered
  std::unordered_set<atom_t> registered;                      // atoms we hold a reference to
  std::unordered_map<atom_t, std::string> names;              // Symbol -> UTF-8 text
  std::unordered_map<atom_t, SourceLocation> module_sources;  // first source of each KB
  QueryContexts contexts;                                     // outlives the watchdog
  std::unique_ptr<Watchdog> watchdog;
  std::unique_ptr<WorkerPool> pool;  // Engine::parallel's workers, made on first use

  explicit EngineImpl(const EngineOptions& o);
  ~EngineImpl();
  EngineImpl(const EngineImpl&) = delete;
  EngineImpl& operator=(const EngineImpl&) = delete;

  // std::logic_error unless the calling thread has a Prolog engine of this
  // Engine (its own thread, or a worker inside parallel()).  Returns it.
  PrologThread& check_thread() const;
  // std::logic_error unless called from the thread that created the engine,
  // outside parallel(): `what` (consult, unload, ...) changes the program.
  void check_main(const char* what) const;
  // std::logic_error unless the calling thread is the one of `serial` (an
  // object made there: `what`).
  void check_bound(std::uint64_t serial, const char* what) const;
  // Set up the calling thread's Prolog engine (flags, runtime globals) as the main one's.
  void init_thread();

  // The calling thread's description of its next ad-hoc query or directive.
  void set_adhoc(std::string_view text, SourceLocation where);
  // The context the calling thread's next query reports (an index of `contexts`).
  void set_context(std::size_t context);

  // Call a runtime predicate.  The runtime catches everything, so a Prolog
  // exception here is an internal error -- except '$aborted', which the
  // watchdog throws when a goal swallowed time_limit_exceeded (catch/3
  // re-throws '$aborted' after running the recovery goal).  `goal` and `tl`
  // (the time limit, s) describe the call in that report.
  bool call(predicate_t pred, term_t args, const char* what, std::string_view goal = {},
            double tl = 0);

  // The module's atom, registered on first use.
  atom_t module_atom(std::string_view m);

  double time_limit_s(const QueryOptions& o) const;
  int64_t stack_limit(const QueryOptions& o) const;
  // The solution bound of `o`: an integer, or inf.
  void put_max(term_t t, const QueryOptions& o) const;
  // Validate `o` and put its time limit (s) into `tl`, its stack limit (bytes) into `sl`.
  void put_limits(term_t tl, term_t sl, const QueryOptions& o) const;

  // Result = ok(X) -> X; error(...) -> throw
  term_t expect_ok1(term_t result);

  // Name/Arity texts as a list of '/'(Name, Arity); Error (usage) for a malformed one.
  void put_pi_list(term_t list, const std::vector<std::string>& pis);

  // Where a KB's text came from (its first source), for reports that have no better place.
  SourceLocation source_of(std::string_view module);

  // Keep `a` alive for the engine's lifetime.
  Symbol adopt(atom_t a);
  // As adopt, but `a` carries a reference of the caller's, dropped if one is held already.
  Symbol adopt_referenced(atom_t a);
  // UTF-8 name of a symbol, cached.
  const std::string& name(Symbol s);
  // "pred(a, 3)"
  std::string to_string(const GroundAtom& atom);

 private:
  void start_prolog();
  void load_runtime();
  void cache_handles();
  void init_runtime();
  void init_table_space();
  [[noreturn]] void throw_aborted(std::string_view goal, double tl);
};

}  // namespace rmdp::kb::detail
