// The watchdog thread that enforces the time limit of every query.
//
// arm() only stores a deadline and a generation number (a clock read and two
// atomic stores: no system call, no wake-up), so it is cheap enough to run
// for every state of a sweep.  The watchdog thread polls every `kTick` while
// something is armed and, once the deadline has passed, raises a Prolog-only
// signal in the Prolog thread (PL_thread_raise is safe from a non-Prolog
// thread).  The signal handler (rmdp_kb_rt:on_timeout/1) asks stage() and
// throws time_limit_exceeded.  Stale signals (query already finished or a
// newer one armed) are ignored because the generation no longer matches.
// While expired, the signal is re-raised every tick, so KB code that catches
// the exception cannot keep running.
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

#include "query_contexts.hpp"
#include "rmdp/2_front_end/kb/options.hpp"

namespace rmdp::kb::detail {

class Watchdog {
 public:
  using clock = std::chrono::steady_clock;
  static constexpr auto kTick = std::chrono::milliseconds(10);
  static constexpr auto kIdleAfter = std::chrono::milliseconds(200);
  static constexpr auto kAbortAfter = std::chrono::milliseconds(250);

  Watchdog(int prolog_thread, int signal, QueryContexts& contexts,
           std::function<void(const Diagnostic&)> on_unresponsive, clock::duration grace)
      : tid_(prolog_thread),
        sig_(signal),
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

  void arm(double seconds) {
    const auto now = clock::now().time_since_epoch();
    const auto d =
        now + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
    deadline_.store(d.count(), std::memory_order_relaxed);
    limit_s_.store(seconds, std::memory_order_relaxed);
    context_.store(contexts_.current, std::memory_order_relaxed);
    armed_.store(++generation_, std::memory_order_release);
    if (idle_.load(std::memory_order_acquire)) {
      std::lock_guard lock(mu_);
      cv_.notify_one();
    }
  }
  void disarm() noexcept { armed_.store(0, std::memory_order_release); }
  [[nodiscard]] QueryContexts& contexts() const noexcept { return contexts_; }
  // Prolog thread: whether the last '$aborted' came from the watchdog (and not from abort/0).
  void note_abort() noexcept { aborted_ = true; }
  bool take_abort() noexcept { return std::exchange(aborted_, false); }
  // 0: not expired; 1: expired (throw time_limit_exceeded); 2: expired for
  // more than kAbortAfter, i.e. the goal caught the exception and went on
  // (throw '$aborted', which catch/3 cannot swallow: it is re-thrown after
  // the recovery goal).
  [[nodiscard]] int stage() const noexcept {
    const auto a = armed_.load(std::memory_order_acquire);
    if (a == 0 || fired_.load(std::memory_order_acquire) != a) return 0;
    const auto since = clock::now().time_since_epoch() -
                       clock::duration(fired_at_.load(std::memory_order_acquire));
    return since > kAbortAfter ? 2 : 1;
  }

 private:
  void run();
  // Sleep while nothing is armed; returns when something is, or on stop.
  void wait_unarmed(std::unique_lock<std::mutex>& lock, clock::time_point now,
                    clock::time_point& last_armed);
  // Past the deadline of generation `g`: signal the Prolog thread, report once after the grace.
  void expire(std::unique_lock<std::mutex>& lock, std::uint64_t g, clock::time_point now,
              clock::duration deadline);
  void report(std::uint64_t g);

  const int tid_;
  const int sig_;
  QueryContexts& contexts_;
  const std::function<void(const Diagnostic&)> on_unresponsive_;
  const clock::duration grace_;
  std::uint64_t reported_ = 0;    // watchdog thread only
  bool aborted_ = false;          // Prolog thread only
  std::uint64_t generation_ = 0;  // written by the Prolog thread only
  std::atomic<std::size_t> context_{0};
  std::atomic<double> limit_s_{0};
  std::atomic<std::uint64_t> armed_{0};
  std::atomic<std::uint64_t> fired_{0};
  std::atomic<clock::rep> deadline_{0};
  std::atomic<clock::rep> fired_at_{0};
  std::atomic<bool> idle_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;  // last: started after the other members exist
};

// Register the runtime's foreign predicates of the time limit (rmdp_arm/1,
// rmdp_disarm/0, rmdp_note_directive/2, rmdp_timeout_stage/1), allocate the
// Prolog signal of on_timeout/1 and start the watchdog they talk to.  Call
// from the Prolog thread, once.
std::unique_ptr<Watchdog> start_watchdog(QueryContexts& contexts, const EngineOptions& options);
// Detach the foreign predicates from `watchdog` and stop it.
void stop_watchdog(std::unique_ptr<Watchdog>& watchdog);

}  // namespace rmdp::kb::detail
