// The worker threads of Engine::parallel, each with a Prolog engine attached for its lifetime.
//
// Creating a Prolog engine costs about a millisecond, and a parallel
// compile calls parallel() once per step of its search: the workers are made
// on first use, kept between calls, and ended with the engine.  A worker's
// engine is set up like the engine's own (stack limit, table space, the
// runtime's per-thread globals) and has a slot of its own in the watchdog.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rmdp::kb::detail {

struct EngineImpl;

class WorkerPool {
 public:
  explicit WorkerPool(EngineImpl& engine) : engine_(engine) {}
  // Ends every worker (each destroys its Prolog engine on its own thread) and joins it.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs body(w) on worker w for w in [1, threads) and body(0) on the calling
  // thread; errors[w] receives what body(w) threw.  Workers missing so far
  // are started first: when one cannot be (no thread, no Prolog engine), that
  // is thrown before any body runs.
  void run(std::size_t threads, const std::function<void(std::size_t)>& body,
           std::vector<std::exception_ptr>& errors);

 private:
  // Start workers until there are `n`.
  void grow(std::size_t n);
  // A worker's thread: its Prolog engine, then each round it takes part in.
  void serve(std::size_t worker);

  EngineImpl& engine_;
  std::mutex mu_;
  std::condition_variable wake_;      // a new round, a started worker, or stop
  std::condition_variable done_;      // the last worker of a round finished
  std::vector<std::thread> threads_;  // worker w is threads_[w - 1]
  std::uint64_t round_ = 0;
  std::size_t round_threads_ = 0;  // workers [1, round_threads_) take part in this round
  std::size_t pending_ = 0;        // of those, the ones still running
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::vector<std::exception_ptr>* errors_ = nullptr;
  std::size_t started_ = 0;         // workers whose engine is up, or that failed
  std::exception_ptr start_error_;  // why the last worker to fail could not start
  bool stop_ = false;
};

}  // namespace rmdp::kb::detail
