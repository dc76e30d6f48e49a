#pragma once
// The kb engine of a test binary whose tests watch the watchdog: it reports an unresponsive
// query through EngineOptions::on_unresponsive into watchdog_reports().

#include <chrono>
#include <mutex>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::test {

/// How long a query may ignore its time limit before the watchdog reports it.
inline constexpr std::chrono::milliseconds watchdog_grace{300};

/// What the watchdog reported, and when (written by its thread: hold mu).
struct WatchdogReports {
  std::mutex mu;
  std::vector<kb::Diagnostic> diagnostics;
  std::vector<std::chrono::steady_clock::time_point> times;
};

inline WatchdogReports& watchdog_reports() {
  static WatchdogReports r;
  return r;
}

/// The process's engine, initialised on first use with watchdog_grace and the reports above.
inline kb::Engine& watched_engine() {
  static kb::Engine& e = []() -> kb::Engine& {
    kb::EngineOptions options;
    options.unresponsive_after = watchdog_grace;
    options.on_unresponsive = [](const kb::Diagnostic& d) {
      std::lock_guard lock(watchdog_reports().mu);
      watchdog_reports().diagnostics.push_back(d);
      watchdog_reports().times.push_back(std::chrono::steady_clock::now());
    };
    return kb::Engine::initialise(options);
  }();
  return e;
}

}  // namespace rmdp::test
