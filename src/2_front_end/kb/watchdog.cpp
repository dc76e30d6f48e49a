// The watchdog thread and the runtime's foreign predicates of the time limit.  See watchdog.hpp.
#include "watchdog.hpp"

#include <SWI-Prolog.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "diagnostics.hpp"
#include "terms.hpp"

namespace rmdp::kb::detail {
namespace {

// The watchdog the foreign predicates talk to; null when no engine runs.
Watchdog* g_watchdog = nullptr;

// Foreign predicates in module rmdp_kb_rt (PL_FA_VARARGS signature).
foreign_t pl_arm(term_t a0, int /*arity*/, void* /*ctx*/) {
  double secs = 0;
  if (!PL_get_float(a0, &secs)) return PL_type_error("float", a0);
  if (g_watchdog != nullptr) g_watchdog->arm(secs);
  return TRUE;
}
foreign_t pl_disarm(term_t, int, void*) {
  if (g_watchdog != nullptr) g_watchdog->disarm();
  return TRUE;
}
// rmdp_note_directive(+File, +Line): the goal directive about to run, for the
// watchdog's report.
foreign_t pl_note_directive(term_t a0, int, void*) {
  if (g_watchdog != nullptr) {
    SourceLocation where{text_of(a0), int_of(a0 + 1), 0};
    g_watchdog->contexts().set_adhoc("in a directive", std::move(where));
  }
  return TRUE;
}
foreign_t pl_timeout_stage(term_t a0, int, void*) {
  const int stage = g_watchdog != nullptr ? g_watchdog->stage() : 0;
  if (stage == 2) g_watchdog->note_abort();  // the handler is about to throw '$aborted'
  return PL_unify_integer(a0, stage);
}

void register_foreign(const char* name, int arity, foreign_t (*function)(term_t, int, void*),
                      const char* what) {
  check(PL_register_foreign_in_module("rmdp_kb_rt", name, arity, reinterpret_cast<void*>(function),
                                      PL_FA_VARARGS),
        what);
}

}  // namespace

void Watchdog::run() {
  std::unique_lock lock(mu_);
  auto last_armed = clock::now();
  while (!stop_) {
    const auto g = armed_.load(std::memory_order_acquire);
    const auto now = clock::now();
    if (g == 0) {
      wait_unarmed(lock, now, last_armed);
      continue;
    }
    last_armed = now;
    const auto d = clock::duration(deadline_.load(std::memory_order_relaxed));
    if (armed_.load(std::memory_order_acquire) != g) continue;  // re-armed meanwhile
    if (now.time_since_epoch() >= d)
      expire(lock, g, now, d);
    else
      cv_.wait_for(lock, std::min<clock::duration>(kTick, d - now.time_since_epoch()));
  }
}

void Watchdog::wait_unarmed(std::unique_lock<std::mutex>& lock, clock::time_point now,
                            clock::time_point& last_armed) {
  if (now - last_armed > kIdleAfter) {  // sleep until the next arm()
    idle_.store(true, std::memory_order_release);
    cv_.wait(lock, [&] { return stop_ || armed_.load(std::memory_order_acquire) != 0; });
    idle_.store(false, std::memory_order_release);
    last_armed = clock::now();
  } else {
    cv_.wait_for(lock, kTick);
  }
}

void Watchdog::expire(std::unique_lock<std::mutex>& lock, std::uint64_t g, clock::time_point now,
                      clock::duration deadline) {
  if (fired_.load(std::memory_order_relaxed) != g) {
    fired_at_.store(now.time_since_epoch().count(), std::memory_order_relaxed);
    fired_.store(g, std::memory_order_release);
  }
  PL_thread_raise(tid_, sig_);
  if (on_unresponsive_ && reported_ != g && now.time_since_epoch() >= deadline + grace_) {
    reported_ = g;
    report(g);
  }
  cv_.wait_for(lock, kTick);
}

// Watchdog thread, holding mu_ (arm() takes it only to wake an idle watchdog).
void Watchdog::report(std::uint64_t g) {
  const std::size_t ctx = context_.load(std::memory_order_relaxed);
  const double limit = limit_s_.load(std::memory_order_relaxed);
  Diagnostic d = contexts_.copy(ctx);
  if (armed_.load(std::memory_order_acquire) != g) return;  // it stopped meanwhile
  std::ostringstream msg;
  msg << "time limit of " << limit << " s exceeded";
  if (!d.message.empty()) msg << " " << d.message;
  msg << ", and the query has not stopped "
      << std::chrono::duration_cast<std::chrono::duration<double>>(grace_).count()
      << " s later (a long built-in call, or code that intercepts the time-limit exception)";
  d.severity = Diagnostic::Severity::error;
  d.kind = ErrorKind::time_limit;
  d.message = msg.str();
  try {
    on_unresponsive_(d);
  } catch (...) {  // a handler that throws must not end the watchdog thread
  }
}

std::unique_ptr<Watchdog> start_watchdog(QueryContexts& contexts, const EngineOptions& options) {
  register_foreign("rmdp_arm", 1, &pl_arm, "register rmdp_arm/1");
  register_foreign("rmdp_disarm", 0, &pl_disarm, "register rmdp_disarm/0");
  register_foreign("rmdp_note_directive", 2, &pl_note_directive, "register rmdp_note_directive/2");
  register_foreign("rmdp_timeout_stage", 1, &pl_timeout_stage, "register rmdp_timeout_stage/1");
  // A Prolog-only signal (number > 32, no OS signal involved) handled
  // synchronously by a Prolog predicate.
  pl_sigaction_t act{};
  act.sa_predicate = PL_predicate("on_timeout", 1, "rmdp_kb_rt");
  act.sa_flags = PLSIG_SYNC;
  const int sig = PL_sigaction(0, &act, nullptr);
  if (sig <= 0) throw std::runtime_error("rmdp::kb: PL_sigaction could not allocate a signal");
  auto watchdog = std::make_unique<Watchdog>(PL_thread_self(), sig, contexts,
                                             options.on_unresponsive, options.unresponsive_after);
  g_watchdog = watchdog.get();
  return watchdog;
}

void stop_watchdog(std::unique_ptr<Watchdog>& watchdog) {
  g_watchdog = nullptr;
  watchdog.reset();
}

}  // namespace rmdp::kb::detail
