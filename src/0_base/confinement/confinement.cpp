// The parent side of run_confined: fork, wait for the child with a deadline while forwarding its
// output and polling the caller's stop callback, and turn every way the child can end into a
// Result, a confinement::Error or rmdp::Stopped.

#include "rmdp/0_base/confinement/confinement.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "confined_child.hpp"
#include "result_frames.hpp"

namespace rmdp::confinement {
namespace {

using namespace detail;
using Clock = std::chrono::steady_clock;

constexpr std::size_t max_forwarded_output = std::size_t{1} << 20;
// How often the parent calls the caller's stop callback while it waits.
constexpr std::chrono::milliseconds stop_poll_interval{100};

std::string mib(std::size_t bytes) {
  return std::to_string((bytes + (1u << 19)) >> 20) + " MiB";
}

std::string seconds(std::chrono::milliseconds d) {
  const auto ms = d.count();
  std::string s = std::to_string(ms / 1000);
  if (ms % 1000 != 0) {
    std::string frac = std::to_string(ms % 1000 + 1000).substr(1);
    while (frac.back() == '0') frac.pop_back();
    s += "." + frac;
  }
  return s + " s";
}

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* description = ::sigdescr_np(sig);
  std::string out =
      abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
  if (description != nullptr) out += std::string(" (") + description + ")";
  return out;
}

struct Pipe {
  int read = -1;
  int write = -1;
  Pipe() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw Error(Failure::setup, std::string("confinement: pipe: ") + std::strerror(errno));
    read = fds[0];
    write = fds[1];
    ::fcntl(read, F_SETFL, O_NONBLOCK);
  }
  ~Pipe() {
    if (read >= 0) ::close(read);
    if (write >= 0) ::close(write);
  }
  void close_write() {
    if (write >= 0) ::close(write);
    write = -1;
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
};

// Reads what is available; false at end of file.
bool drain(int fd, std::string& into, std::size_t cap, bool& overflow) {
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      const auto k = static_cast<std::size_t>(n);
      if (into.size() + k > cap) {
        overflow = true;
        into.append(buffer, cap - std::min(cap, into.size()));
      } else {
        into.append(buffer, k);
      }
      continue;
    }
    if (n == 0) return false;
    if (errno == EINTR) continue;
    return true;  // EAGAIN: nothing more for now
  }
}

std::string denied_list(const std::vector<std::string>& denied) {
  std::string out;
  for (const std::string& d : denied) {
    if (out.find(d) != std::string::npos) continue;
    if (!out.empty()) out += ", ";
    out += d;
  }
  return out;
}

// How the child ended, as the parent saw it.
struct Ending {
  std::string bytes;  // everything the child wrote to the result pipe
  bool bytes_overflow = false;
  bool timed_out = false;
  bool stopped = false;           // the stop callback returned true
  std::exception_ptr stop_error;  // what the stop callback threw
  std::chrono::milliseconds waited{0};
  int status = 0;  // of wait4
  rusage usage{};
};

// Waits for the child until it ends, the deadline passes or `stop` asks to stop (then kills it),
// forwarding what it prints to stderr when the settings ask for it and killing it when its result
// grows too large. The child is reaped whichever way it ended.
Ending wait_for_child(pid_t pid, Pipe& result, Pipe& output, Clock::time_point start,
                      const Settings& settings, const std::function<bool()>& stop) {
  const Clock::time_point deadline = start + settings.wall_clock_limit;
  Clock::time_point next_stop_poll = start;
  // A pidfd tells when the child has ended even if a descriptor of its pipes leaked elsewhere.
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  Ending e;
  std::string forwarded;
  bool output_overflow = false, result_open = true, output_open = true, exited = false;
  const std::size_t result_cap = settings.memory_limit_bytes + 64;
  auto forward = [&] {
    if (settings.forward_output && !forwarded.empty())
      write_all(2, forwarded.data(), forwarded.size());
    forwarded.clear();
  };
  while (!exited) {
    const auto now = Clock::now();
    if (now >= deadline) {
      e.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (stop && now >= next_stop_poll) {
      try {
        e.stopped = stop();
      } catch (...) {
        e.stop_error = std::current_exception();
      }
      if (e.stopped || e.stop_error) {
        e.waited = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
        ::kill(pid, SIGKILL);
        break;
      }
      next_stop_poll = now + stop_poll_interval;
    }
    pollfd fds[3];
    nfds_t n = 0;
    if (result_open) fds[n++] = {result.read, POLLIN, 0};
    if (output_open) fds[n++] = {output.read, POLLIN, 0};
    if (pidfd >= 0) fds[n++] = {pidfd, POLLIN, 0};
    const Clock::time_point until = stop ? std::min(deadline, next_stop_poll) : deadline;
    auto wait = std::chrono::ceil<std::chrono::milliseconds>(until - now).count();
    if (pidfd < 0) wait = std::min<decltype(wait)>(wait, 20);
    ::poll(fds, n, static_cast<int>(std::min<decltype(wait)>(wait, 1000 * 60)));
    if (result_open) result_open = drain(result.read, e.bytes, result_cap, e.bytes_overflow);
    if (output_open) {
      bool ignored = false;
      output_open = drain(output.read, forwarded, max_forwarded_output, ignored);
      output_overflow = output_overflow || ignored;
      forward();
    }
    if (e.bytes_overflow) {
      ::kill(pid, SIGKILL);
      break;
    }
    const pid_t w = ::wait4(pid, &e.status, WNOHANG, &e.usage);
    // ECHILD: the process ignores SIGCHLD and the kernel reaped the child; its frames still tell.
    if (w == pid || (w < 0 && errno == ECHILD)) exited = true;
  }
  if (!exited) {
    while (::wait4(pid, &e.status, 0, &e.usage) < 0 && errno == EINTR) {
    }
  }
  if (pidfd >= 0) ::close(pidfd);
  // What the child wrote before it ended is all in the pipes now.
  if (result_open) drain(result.read, e.bytes, result_cap, e.bytes_overflow);
  if (output_open) {
    bool ignored = false;
    drain(output.read, forwarded, max_forwarded_output, ignored);
    forward();
  }
  return e;
}

// A child killed by a signal: the CPU-time backstop, a refused call made with signals blocked, or
// a crash (attributed to memory when the peak was near the limit).
[[noreturn]] void throw_signalled(const Ending& e, const Settings& settings, std::size_t peak,
                                  const std::string& budget, const std::string& refused) {
  const int sig = WTERMSIG(e.status);
  if (sig == SIGXCPU ||
      (sig == SIGKILL &&
       e.usage.ru_utime.tv_sec + e.usage.ru_stime.tv_sec >=
           std::chrono::ceil<std::chrono::seconds>(settings.wall_clock_limit).count() + 2))
    throw Error(Failure::time_limit,
                "confined work exceeded its CPU-time limit (the wall-clock limit of " +
                    seconds(settings.wall_clock_limit) + " plus 2 s) and was killed");
  if (sig == SIGSYS)
    throw Error(
        Failure::denied,
        "confined work was killed for a forbidden system call made with signals blocked (such as "
        "creating a process)" +
            refused);
  std::string message = "confined work crashed with " + signal_name(sig) + " after using " +
                        mib(peak) + " of " + budget;
  if (peak * 10 >= settings.memory_limit_bytes * 9)
    throw Error(Failure::memory_limit, message + " (it probably ran out of memory)" + refused);
  throw Error(Failure::crashed, message + refused);
}

// The child's result, or the error that says how it ended without one.
Result interpret(Ending e, const Settings& settings) {
  if (e.stop_error) std::rethrow_exception(e.stop_error);
  if (e.stopped)
    throw Stopped("confined work stopped on request after " + seconds(e.waited) +
                  " and was killed");
  Frames frames = parse_frames(e.bytes);
  std::vector<std::string> denied;
  for (const int number : frames.denied) denied.push_back(system_call_name(number));
  const std::string refused =
      denied.empty() ? "" : "; the confinement refused the system call(s) " + denied_list(denied);
  const std::size_t peak = static_cast<std::size_t>(e.usage.ru_maxrss) * 1024;
  const std::string budget = "the memory limit of " + mib(settings.memory_limit_bytes);

  if (e.timed_out)
    throw Error(Failure::time_limit, "confined work exceeded the wall-clock limit of " +
                                         seconds(settings.wall_clock_limit) + " and was killed" +
                                         refused);
  if (e.bytes_overflow)
    throw Error(Failure::memory_limit,
                "confined work returned more than " + budget + " and was killed");
  if (WIFSIGNALED(e.status)) throw_signalled(e, settings, peak, budget, refused);
  switch (frames.type) {
    case frame_result:
      return Result{std::move(frames.payload), std::move(denied), peak};
    case frame_memory:
      throw Error(Failure::memory_limit,
                  "confined work ran out of " + budget + " (peak " + mib(peak) + ")");
    case frame_exception:
      throw Error(Failure::exception, frames.payload + refused);
    case frame_setup:
      throw Error(Failure::setup, "confinement could not be set up: " + frames.payload);
    default:
      break;
  }
  const int code = WIFEXITED(e.status) ? WEXITSTATUS(e.status) : -1;
  throw Error(Failure::crashed, "confined work ended (exit status " + std::to_string(code) +
                                    ") without a result" + refused);
}

}  // namespace

Result run_confined(const std::function<std::string()>& work, const Settings& settings,
                    const std::function<bool()>& stop) {
  if (settings.memory_limit_bytes < (std::size_t{64} << 20))
    throw std::invalid_argument("confinement: the memory limit must be at least 64 MiB");
  if (settings.wall_clock_limit <= std::chrono::milliseconds::zero())
    throw std::invalid_argument("confinement: the wall-clock limit must be positive");

  Pipe result;
  Pipe output;
  const auto start = Clock::now();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw Error(Failure::setup, std::string("confinement: fork: ") + std::strerror(errno));
  if (pid == 0) run_child(work, result.write, output.write, settings);
  result.close_write();
  output.close_write();
  return interpret(wait_for_child(pid, result, output, start, settings, stop), settings);
}

}  // namespace rmdp::confinement
