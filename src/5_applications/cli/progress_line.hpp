#pragma once
// The one line of progress `rmdp learn` and `rmdp run` show on standard error, rewritten in place.
// It always ends with a newline, so that the shell's prompt or the next message never lands after
// it: at the last update, when the line goes out of scope (also when an error unwinds through
// it), and when a signal ends the process (end_progress_line_from_signal).

#include <chrono>
#include <string>

namespace rmdp::cli {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { end(); }

  /// Whether an update is to be shown now: at most ten a second, the last one always.
  bool due(bool last);
  /// Shows `text` in place of the line ("\r" + text); `last` ends the line.
  void show(const std::string& text, bool last);
  /// Ends the line with a newline if one is open.
  void end();

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

/// Ends an open progress line with write(2); async-signal-safe, for signal handlers.
void end_progress_line_from_signal() noexcept;

/// For a command that does not stop gracefully on SIGINT and SIGTERM: ends an open progress line,
/// then lets the signal end the process as it would have (exit status 130 / 143 in the shell).
void end_progress_line_on_signals();

}  // namespace rmdp::cli
