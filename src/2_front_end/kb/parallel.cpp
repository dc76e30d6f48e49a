// rmdp::kb::Engine::parallel: several Prolog engines, one per thread, running queries at once.
//
// Each worker but the first runs on a thread of its own (worker_pool.hpp),
// with a Prolog engine attached (PL_thread_attach_engine): its own stacks
// under the engine's stack limit, its own slot of the watchdog (so that the
// time limit of a query interrupts the thread that runs it), its own ad-hoc
// query context, and its own clauses of thread-local fluents.  The program
// (modules, clauses, the sandbox's tables) is shared and read-only meanwhile:
// consult, unload and the declarations are refused while parallel() runs.
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine_impl.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "worker_pool.hpp"

namespace rmdp::kb {
namespace {

// Marks the engine as running parallel() for the scope.
class ParallelScope {
 public:
  ParallelScope(detail::EngineImpl& engine, std::size_t threads) : engine_(engine) {
    engine_.parallel_threads.store(threads);
    engine_.in_parallel.store(true);
  }
  ~ParallelScope() {
    engine_.in_parallel.store(false);
    engine_.parallel_threads.store(0);
  }
  ParallelScope(const ParallelScope&) = delete;
  ParallelScope& operator=(const ParallelScope&) = delete;

 private:
  detail::EngineImpl& engine_;
};

}  // namespace

void Engine::parallel(std::size_t threads, const std::function<void(std::size_t worker)>& body) {
  detail::EngineImpl& I = *impl_;
  I.check_main("parallel");
  if (threads == 0 || threads > kMaxParallelThreads)
    throw std::invalid_argument("rmdp::kb::Engine::parallel: threads must be from 1 to " +
                                std::to_string(kMaxParallelThreads) + ", not " +
                                std::to_string(threads));
  const ParallelScope scope(I, threads);
  if (threads == 1) {
    body(0);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  if (!I.pool) I.pool = std::make_unique<detail::WorkerPool>(I);
  I.pool->run(threads, body, errors);
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace rmdp::kb
