#include "progress_line.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace rmdp::cli {
namespace {

// Whether a line is open, read by signal handlers; one line at a time in the program.
std::atomic<bool> line_open{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void end_line_and_die(int signal_number) {
  end_progress_line_from_signal();
  // SA_RESETHAND restored the default action; the signal is delivered again on return.
  ::raise(signal_number);
}

}  // namespace

bool ProgressLine::due(bool last) {
  if (!enabled_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (!last && now - last_ < std::chrono::milliseconds(100)) return false;
  last_ = now;
  return true;
}

void ProgressLine::show(const std::string& text, bool last) {
  if (!enabled_) return;
  line_open.store(true);  // first: a signal during the write still ends the line
  std::fprintf(stderr, "\r%s", text.c_str());
  if (last) {
    std::fputc('\n', stderr);
    line_open.store(false);
  }
  std::fflush(stderr);
}

void ProgressLine::end() {
  if (!line_open.exchange(false)) return;
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void end_progress_line_from_signal() noexcept {
  // stderr is unbuffered, so what fprintf wrote is already out; only the newline is missing.
  if (line_open.exchange(false)) (void)!::write(STDERR_FILENO, "\n", 1);
}

void end_progress_line_on_signals() {
  struct sigaction action {};
  action.sa_handler = end_line_and_die;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

}  // namespace rmdp::cli
