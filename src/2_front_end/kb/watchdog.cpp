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
// The calling thread's slot of g_watchdog.
thread_local Watchdog::Slot* t_slot = nullptr;

// Foreign predicates in module rmdp_kb_rt (PL_FA_VARARGS signature).
foreign_t pl_arm(term_t a0, int /*arity*/, void* /*ctx*/) {
  double secs = 0;
  if (!PL_get_float(a0, &secs)) return PL_type_error("float", a0);
  if (Watchdog::Slot* s = current_slot()) g_watchdog->arm(*s, secs);
  return TRUE;
}
foreign_t pl_disarm(term_t, int, void*) {
  if (Watchdog::Slot* s = current_slot()) Watchdog::disarm(*s);
  return TRUE;
}
// rmdp_note_directive(+File, +Line): the goal directive about to run, for the
// watchdog's report.
foreign_t pl_note_directive(term_t a0, int, void*) {
  if (Watchdog::Slot* s = current_slot()) {
    SourceLocation where{text_of(a0), int_of(a0 + 1), 0};
    g_watchdog->contexts().set(s->adhoc, "in a directive", std::move(where));
    s->current = s->adhoc;
  }
  return TRUE;
}
// rmdp_timeout_stage(-Stage), for the signal handler: 0 when the signal is stale; 1 to throw
// time_limit_exceeded; 2 when that was thrown for this arm() already and the query went on for
// more than kAbortAfter since its deadline: throw '$aborted'.  The slot, not a Prolog global
// variable, remembers the throw: arm() starts a new generation, so that each arm needs no reset.
foreign_t pl_timeout_stage(term_t a0, int, void*) {
  Watchdog::Slot* s = current_slot();
  int stage = s != nullptr ? Watchdog::stage(*s) : 0;
  if (stage == 0) return PL_unify_integer(a0, 0);
  // Only this thread arms its slot: `armed` cannot change under us.
  const std::uint64_t generation = s->armed.load(std::memory_order_relaxed);
  if (stage == 2) s->aborted = true;  // the handler may be about to throw '$aborted'
  if (stage == 2 && s->thrown != generation) stage = 1;  // the first throw, however late
  s->thrown = generation;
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
    const auto now = clock::now();
    bool armed = false;
    clock::duration wait = kTick;
    for (const auto& s : slots_) {
      const auto g = s->armed.load(std::memory_order_acquire);
      if (g == 0) continue;
      armed = true;
      const auto d = clock::duration(s->deadline.load(std::memory_order_relaxed));
      if (s->armed.load(std::memory_order_acquire) != g) continue;  // re-armed meanwhile
      if (now.time_since_epoch() >= d)
        expire(*s, g, now, d);
      else
        wait = std::min<clock::duration>(wait, d - now.time_since_epoch());
    }
    if (!armed) {
      wait_unarmed(lock, now, last_armed);
      continue;
    }
    last_armed = now;
    cv_.wait_for(lock, wait);
  }
}

bool Watchdog::any_armed() const {
  return std::any_of(slots_.begin(), slots_.end(),
                     [](const std::unique_ptr<Slot>& s) { return s->armed.load() != 0; });
}

void Watchdog::wait_unarmed(std::unique_lock<std::mutex>& lock, clock::time_point now,
                            clock::time_point& last_armed) {
  if (now - last_armed > kIdleAfter) {  // sleep until the next arm()
    idle_.store(true);
    cv_.wait(lock, [&] { return stop_ || any_armed(); });
    idle_.store(false);
    last_armed = clock::now();
  } else {
    cv_.wait_for(lock, kTick);
  }
}

// Watchdog thread, holding mu_: `s` stays in slots_ (and its thread's engine alive) meanwhile.
void Watchdog::expire(Slot& s, std::uint64_t g, clock::time_point now, clock::duration deadline) {
  if (s.fired.load(std::memory_order_relaxed) != g) {
    s.fired_at.store(now.time_since_epoch().count(), std::memory_order_relaxed);
    s.fired.store(g, std::memory_order_release);
  }
  PL_thread_raise(s.tid, sig_);
  if (on_unresponsive_ && s.reported != g && now.time_since_epoch() >= deadline + grace_) {
    s.reported = g;
    report(s, g);
  }
}

// Watchdog thread, holding mu_ (arm() takes it only to wake an idle watchdog).
void Watchdog::report(Slot& s, std::uint64_t g) {
  const std::size_t ctx = s.context.load(std::memory_order_relaxed);
  const double limit = s.limit_s.load(std::memory_order_relaxed);
  Diagnostic d = contexts_.copy(ctx);
  if (s.armed.load(std::memory_order_acquire) != g) return;  // it stopped meanwhile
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
  auto watchdog = std::make_unique<Watchdog>(sig, contexts, options.on_unresponsive,
                                             options.unresponsive_after);
  g_watchdog = watchdog.get();
  attach_thread(0);  // the engine's own thread: its ad-hoc slot is slot 0
  return watchdog;
}

void stop_watchdog(std::unique_ptr<Watchdog>& watchdog) {
  g_watchdog = nullptr;
  t_slot = nullptr;
  watchdog.reset();
}

Watchdog::Slot* current_slot() noexcept {
  return g_watchdog != nullptr ? t_slot : nullptr;
}

Watchdog::Slot* attach_thread(std::size_t adhoc_context) {
  if (g_watchdog == nullptr) throw std::logic_error("rmdp::kb: the watchdog is not running");
  t_slot = g_watchdog->add(PL_thread_self(), adhoc_context);
  return t_slot;
}

void detach_thread() noexcept {
  if (g_watchdog != nullptr && t_slot != nullptr) g_watchdog->remove(t_slot);
  t_slot = nullptr;
}

}  // namespace rmdp::kb::detail
