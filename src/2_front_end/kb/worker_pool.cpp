// The worker threads of Engine::parallel.  See worker_pool.hpp.
#include "worker_pool.hpp"

#include <SWI-Prolog.h>
#include <signal.h>

#include <stdexcept>
#include <string>
#include <system_error>

#include "engine_impl.hpp"
#include "watchdog.hpp"

namespace rmdp::kb::detail {
namespace {

// A Prolog engine attached to the calling thread, set up like the engine's
// own, for the lifetime of the object.
class WorkerEngine {
 public:
  explicit WorkerEngine(EngineImpl& engine) : engine_(engine) {
    ::sigaltstack(nullptr, &alt_stack_);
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
    set_current_thread(&thread_);
    adhoc_ = engine.contexts.acquire_adhoc();
    try {
      thread_.slot = attach_thread(adhoc_);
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
  // The watchdog lets go of the thread before its Prolog engine goes.  A new
  // engine points the thread's signal stack at a buffer of its own, which
  // destroying the engine frees but does not unset: the thread gets back the
  // signal stack it had (none, or a sanitizer's) first.
  void release() noexcept {
    detach_thread();
    engine_.contexts.release_adhoc(adhoc_);
    set_current_thread(nullptr);
    ::sigaltstack(&alt_stack_, nullptr);
    PL_thread_destroy_engine();
  }

  EngineImpl& engine_;
  stack_t alt_stack_{};
  PrologThread thread_;
  std::size_t adhoc_ = 0;
};

}  // namespace

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::grow(std::size_t n) {
  while (threads_.size() < n) {
    const std::size_t worker = threads_.size() + 1;
    try {
      threads_.emplace_back([this, worker] { serve(worker); });
    } catch (const std::system_error& e) {
      throw std::system_error(e.code(),
                              "rmdp::kb::Engine::parallel: could not start the thread "
                              "of worker " +
                                  std::to_string(worker) +
                                  " (out of memory, or a limit on threads)");
    }
    std::unique_lock lock(mu_);
    wake_.wait(lock, [&] { return started_ == threads_.size(); });
    if (start_error_) {  // its thread has ended: forget it
      const std::exception_ptr error = std::exchange(start_error_, nullptr);
      --started_;
      lock.unlock();
      threads_.back().join();
      threads_.pop_back();
      std::rethrow_exception(error);
    }
  }
}

void WorkerPool::serve(std::size_t worker) {
  std::unique_ptr<WorkerEngine> prolog;
  try {
    prolog = std::make_unique<WorkerEngine>(engine_);
  } catch (...) {
    {
      std::lock_guard lock(mu_);
      start_error_ = std::current_exception();
      ++started_;
    }
    wake_.notify_all();
    return;
  }
  std::unique_lock lock(mu_);
  ++started_;
  wake_.notify_all();
  std::uint64_t seen = round_;
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || round_ != seen; });
    if (stop_) break;
    seen = round_;
    if (worker >= round_threads_) continue;  // not needed this time
    const auto& body = *body_;
    auto& errors = *errors_;
    lock.unlock();
    try {
      body(worker);
    } catch (...) {
      errors[worker] = std::current_exception();
    }
    lock.lock();
    if (--pending_ == 0) done_.notify_all();
  }
  lock.unlock();
  prolog.reset();  // on this thread, which owns the Prolog engine
}

void WorkerPool::run(std::size_t threads, const std::function<void(std::size_t)>& body,
                     std::vector<std::exception_ptr>& errors) {
  grow(threads - 1);
  {
    std::lock_guard lock(mu_);
    body_ = &body;
    errors_ = &errors;
    round_threads_ = threads;
    pending_ = threads - 1;
    ++round_;
  }
  wake_.notify_all();
  try {
    body(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  std::unique_lock lock(mu_);
  done_.wait(lock, [&] { return pending_ == 0; });
  body_ = nullptr;
  errors_ = nullptr;
}

}  // namespace rmdp::kb::detail
