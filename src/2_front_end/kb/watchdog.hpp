// The watchdog thread that enforces the time limit of every query, on every Prolog thread.
//
// Each Prolog thread that runs queries (the engine's own, and each worker of
// Engine::parallel) has a Slot.  arm() only stores a deadline and a
// generation number in the caller's slot (a clock read and a few atomic
// stores: no system call, no wake-up), so it is cheap enough to run for
// every state of a sweep.  The watchdog thread polls every `kTick` while
// some slot is armed and, once a slot's deadline has passed, raises a
// Prolog-only signal in that slot's Prolog thread (PL_thread_raise is safe
// from a non-Prolog thread).  The signal handler (rmdp_kb_rt:on_timeout/1)
// asks stage() of its own thread's slot and throws time_limit_exceeded.
// Stale signals (query already finished or a newer one armed) are ignored
// because the generation no longer matches.  While expired, the signal is
// re-raised every tick, so KB code that catches the exception cannot keep
// running.  A slot is added and removed under the watchdog's mutex, which
// the watchdog holds while it raises signals: once remove() returns, no
// signal reaches that thread any more, and its Prolog engine can go.
//
// A single long built-in (a 10^9-character atom, 7^1000000000) handles no
// signal until it returns, and code that intercepts every exception can
// outlast the abort.  If a query is still running `grace` after its
// deadline, the watchdog calls the on_unresponsive handler once, from its
// own thread, with the context recorded when the query was armed.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "query_contexts.hpp"
#include "rmdp/2_front_end/kb/options.hpp"

namespace rmdp::kb::detail {

class Watchdog {
 public:
  using clock = std::chrono::steady_clock;
  static constexpr auto kTick = std::chrono::milliseconds(10);
  static constexpr auto kIdleAfter = std::chrono::milliseconds(200);
  static constexpr auto kAbortAfter = std::chrono::milliseconds(250);

  // The time limit of one Prolog thread.  Plain members belong to that
  // thread (or, for `reported`, to the watchdog); atomics are shared.
  struct Slot {
    Slot(int prolog_thread, std::size_t adhoc_context)
        : tid(prolog_thread), adhoc(adhoc_context), current(adhoc_context) {}
    const int tid;             // its Prolog thread id, for PL_thread_raise
    const std::size_t adhoc;   // its QueryContexts slot for ad-hoc queries and directives
    std::size_t current;       // the context of the next arm()
    bool aborted = false;      // whether the last '$aborted' came from the watchdog
    std::uint64_t thrown = 0;  // the generation whose time-limit exception was thrown
    std::uint64_t generation = 0;
    std::uint64_t reported = 0;  // watchdog thread only
    std::atomic<std::size_t> context{0};
    std::atomic<double> limit_s{0};
    std::atomic<std::uint64_t> armed{0};
    std::atomic<std::uint64_t> fired{0};
    std::atomic<clock::rep> deadline{0};
    std::atomic<clock::rep> fired_at{0};
  };

  Watchdog(int signal, QueryContexts& contexts,
           std::function<void(const Diagnostic&)> on_unresponsive, clock::duration grace)
      : sig_(signal),
        contexts_(contexts),
        on_unresponsive_(std::move(on_unresponsive)),
        grace_(grace),
        thread_([this] { run(); }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  // A slot for the Prolog thread `prolog_thread`, reporting ad-hoc queries from `adhoc_context`.
  Slot* add(int prolog_thread, std::size_t adhoc_context) {
    auto slot = std::make_unique<Slot>(prolog_thread, adhoc_context);
    std::lock_guard lock(mu_);
    slots_.push_back(std::move(slot));
    return slots_.back().get();
  }
  // Forget `slot`: afterwards no signal is raised in its thread.
  void remove(Slot* slot) {
    std::lock_guard lock(mu_);
    std::erase_if(slots_, [slot](const std::unique_ptr<Slot>& s) { return s.get() == slot; });
  }

  // The slot's own thread.
  void arm(Slot& s, double seconds) {
    const auto now = clock::now().time_since_epoch();
    const auto d =
        now + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
    s.deadline.store(d.count(), std::memory_order_relaxed);
    s.limit_s.store(seconds, std::memory_order_relaxed);
    s.context.store(s.current, std::memory_order_relaxed);
    // seq_cst with idle_: either the watchdog sees this slot armed, or we see it idle.
    s.armed.store(++s.generation);
    if (idle_.load()) {
      std::lock_guard lock(mu_);
      cv_.notify_one();
    }
  }
  static void disarm(Slot& s) noexcept { s.armed.store(0, std::memory_order_release); }
  [[nodiscard]] QueryContexts& contexts() const noexcept { return contexts_; }
  // 0: not expired; 1: expired (throw time_limit_exceeded); 2: expired for
  // more than kAbortAfter, i.e. the goal caught the exception and went on
  // (throw '$aborted', which catch/3 cannot swallow: it is re-thrown after
  // the recovery goal).
  [[nodiscard]] static int stage(const Slot& s) noexcept {
    const auto a = s.armed.load(std::memory_order_acquire);
    if (a == 0 || s.fired.load(std::memory_order_acquire) != a) return 0;
    const auto since = clock::now().time_since_epoch() -
                       clock::duration(s.fired_at.load(std::memory_order_acquire));
    return since > kAbortAfter ? 2 : 1;
  }

 private:
  void run();
  [[nodiscard]] bool any_armed() const;
  // Sleep while nothing is armed; returns when something is, or on stop.
  void wait_unarmed(std::unique_lock<std::mutex>& lock, clock::time_point now,
                    clock::time_point& last_armed);
  // Past the deadline of generation `g` of `s`: signal its thread, report once after the grace.
  void expire(Slot& s, std::uint64_t g, clock::time_point now, clock::duration deadline);
  void report(Slot& s, std::uint64_t g);

  const int sig_;
  QueryContexts& contexts_;
  const std::function<void(const Diagnostic&)> on_unresponsive_;
  const clock::duration grace_;
  std::atomic<bool> idle_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Slot>> slots_;  // under mu_
  bool stop_ = false;
  std::thread thread_;  // last: started after the other members exist
};

// Register the runtime's foreign predicates of the time limit (rmdp_arm/1,
// rmdp_disarm/0, rmdp_note_directive/2, rmdp_timeout_stage/1), allocate the
// Prolog signal of on_timeout/1 and start the watchdog they talk to.  Call
// from the Prolog thread that made the engine, once.
std::unique_ptr<Watchdog> start_watchdog(QueryContexts& contexts, const EngineOptions& options);
// Detach the foreign predicates from `watchdog` and stop it.
void stop_watchdog(std::unique_ptr<Watchdog>& watchdog);

// The calling thread's slot (set by attach_thread), or null.
Watchdog::Slot* current_slot() noexcept;
// Give the calling Prolog thread a slot of the running watchdog (its ad-hoc
// queries reported from `adhoc_context`), or take it away again.
Watchdog::Slot* attach_thread(std::size_t adhoc_context);
void detach_thread() noexcept;

}  // namespace rmdp::kb::detail
