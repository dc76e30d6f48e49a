// rmdp::kb::Engine::parallel: several Prolog engines, one per thread, running queries at once.
//
// Each worker but the first runs on a thread of its own, with a Prolog
// engine attached for the call (PL_thread_attach_engine): its own stacks
// under the engine's stack limit, its own slot of the watchdog (so that the
// time limit of a query interrupts the thread that runs it), its own ad-hoc
// query context, and its own clauses of thread-local fluents.  The program
// (modules, clauses, the sandbox's tables) is shared and read-only meanwhile:
// consult, unload and the declarations are refused while parallel() runs.
#include <SWI-Prolog.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine_impl.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "watchdog.hpp"

namespace rmdp::kb {
namespace {

// Marks the engine as running parallel() for the scope.
class ParallelScope {
 public:
  explicit ParallelScope(detail::EngineImpl& engine) : engine_(engine) {
    engine_.in_parallel.store(true);
  }
  ~ParallelScope() { engine_.in_parallel.store(false); }
  ParallelScope(const ParallelScope&) = delete;
  ParallelScope& operator=(const ParallelScope&) = delete;

 private:
  detail::EngineImpl& engine_;
};

// A Prolog engine attached to the calling thread, set up like the engine's
// own, for the lifetime of the object.
class WorkerEngine {
 public:
  explicit WorkerEngine(detail::EngineImpl& engine) : engine_(engine) {
    PL_thread_attr_t attr{};
    // Without these an attached engine gets SWI-Prolog's defaults (1 GB), not the engine's.
    attr.stack_limit = engine.options.stack_limit_bytes;
    attr.table_space = engine.options.stack_limit_bytes;
    attr.flags = PL_THREAD_NO_DEBUG;
    if (PL_thread_attach_engine(&attr) < 0)
      throw std::runtime_error(
          "rmdp::kb::Engine::parallel: could not create a Prolog engine for a worker thread");
    thread_.engine = &engine;
    thread_.serial = ++engine.serials;
    detail::set_current_thread(&thread_);
    adhoc_ = engine.contexts.acquire_adhoc();
    try {
      thread_.slot = detail::attach_thread(adhoc_);
      engine.init_thread();
    } catch (...) {
      release();
      throw;
    }
  }
  ~WorkerEngine() { release(); }
  WorkerEngine(const WorkerEngine&) = delete;
  WorkerEngine& operator=(const WorkerEngine&) = delete;

 private:
  // The watchdog lets go of the thread before its Prolog engine goes.
  void release() noexcept {
    detail::detach_thread();
    engine_.contexts.release_adhoc(adhoc_);
    detail::set_current_thread(nullptr);
    PL_thread_destroy_engine();
  }

  detail::EngineImpl& engine_;
  detail::PrologThread thread_;
  std::size_t adhoc_ = 0;
};

void run_worker(detail::EngineImpl& engine, std::size_t worker,
                const std::function<void(std::size_t)>& body, std::exception_ptr& error) {
  try {
    WorkerEngine prolog(engine);
    body(worker);
  } catch (...) {
    error = std::current_exception();
  }
}

}  // namespace

void Engine::parallel(std::size_t threads, const std::function<void(std::size_t worker)>& body) {
  detail::EngineImpl& I = *impl_;
  I.check_main("parallel");
  if (threads == 0 || threads > kMaxParallelThreads)
    throw std::invalid_argument("rmdp::kb::Engine::parallel: threads must be from 1 to " +
                                std::to_string(kMaxParallelThreads) + ", not " +
                                std::to_string(threads));
  const ParallelScope scope(I);
  if (threads == 1) {
    body(0);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  try {
    for (std::size_t w = 1; w < threads; ++w)
      workers.emplace_back([&I, &body, &errors, w] { run_worker(I, w, body, errors[w]); });
  } catch (...) {  // no thread for every worker (std::system_error): undo, report that
    for (std::thread& t : workers) t.join();
    throw;
  }
  try {
    body(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& t : workers) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace rmdp::kb
