#include "confined_child.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <new>
#include <stdexcept>

#include "result_frames.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"
#include "system_call_filter.hpp"

namespace rmdp::confinement::detail {
namespace {

#if defined(__SANITIZE_ADDRESS__)
#define RMDP_CONFINEMENT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define RMDP_CONFINEMENT_SANITIZED 1
#endif
#endif
#ifndef RMDP_CONFINEMENT_SANITIZED
#define RMDP_CONFINEMENT_SANITIZED 0
#endif

#if !RMDP_CONFINEMENT_SANITIZED
// Total size of the child's mappings (the first field of /proc/self/statm, in pages); 0 if unknown.
std::size_t inherited_address_space() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buffer[128];
  const ssize_t n = ::read(fd, buffer, sizeof buffer - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buffer[n] = '\0';
  const unsigned long long pages = std::strtoull(buffer, nullptr, 10);
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}
#endif

// Only ever lowers a limit: a stricter limit the caller already runs under (a `ulimit -v` in the
// user's shell, a batch system's) stays in force, and raising a hard limit would fail anyway.
void set_limit(int resource, rlim_t soft, rlim_t hard, const char* name) {
  rlimit current{};
  if (::getrlimit(resource, &current) != 0) setup_failed(std::string("getrlimit(") + name + ")");
  const rlim_t new_hard = std::min(hard, current.rlim_max);
  const rlim_t new_soft = std::min({soft, current.rlim_cur, new_hard});
  const rlimit limit{new_soft, new_hard};
  if (::setrlimit(resource, &limit) != 0) setup_failed(std::string("setrlimit(") + name + ")");
}

// The result pipe on result_fd, stdin on /dev/null, stdout and stderr on the output pipe, and no
// other descriptor of the parent.
void redirect_descriptors(int result_write, int output_write) {
  // Move both pipes above the standard descriptors first, so that no dup2 below overwrites one.
  const int result_high = ::fcntl(result_write, F_DUPFD, 10);
  const int output_high = ::fcntl(output_write, F_DUPFD, 10);
  if (result_high < 0 || output_high < 0 || ::dup2(result_high, result_fd) < 0) ::_exit(125);
  const int null = ::open("/dev/null", O_RDONLY);
  if (null < 0 || ::dup2(null, 0) < 0) setup_failed("/dev/null");
  if (::dup2(output_high, 1) < 0 || ::dup2(output_high, 2) < 0) setup_failed("dup2");
  if (::close_range(result_fd + 1, ~0U, 0) != 0) {
    for (int fd = result_fd + 1; fd < 65536; ++fd) ::close(fd);
  }
}

// Memory, CPU time, file size, core dumps, open files, message queues.
void set_limits(const Settings& settings) {
  // The budget is what the work may add to the address space the child inherited: an embedding
  // program may already map more than the budget (libraries, other threads' stacks, its heap).
  // The sanitizers' shadow memory would not fit: no address-space limit in those builds.
#if !RMDP_CONFINEMENT_SANITIZED
  const rlim_t memory =
      static_cast<rlim_t>(inherited_address_space() + settings.memory_limit_bytes);
  set_limit(RLIMIT_AS, memory, memory, "RLIMIT_AS");
#endif
  const auto cpu = static_cast<rlim_t>(
      std::chrono::ceil<std::chrono::seconds>(settings.wall_clock_limit).count() + 2);
  set_limit(RLIMIT_CPU, cpu, cpu + 1, "RLIMIT_CPU");
  set_limit(RLIMIT_FSIZE, 0, 0, "RLIMIT_FSIZE");
  set_limit(RLIMIT_CORE, 0, 0, "RLIMIT_CORE");
  set_limit(RLIMIT_NOFILE, 256, 256, "RLIMIT_NOFILE");
  // No RLIMIT_NPROC: it counts the user's threads too (so it would stop Prolog's watchdog thread
  // for a non-root user) and does not apply to root; the filter stops process creation for both.
  set_limit(RLIMIT_MSGQUEUE, 0, 0, "RLIMIT_MSGQUEUE");
}

// Everything between fork and the work: descriptors, limits, the SIGSYS handler, the filter.
void confine_child(int result_write, int output_write, const Settings& settings) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the child never outlives a killed parent
  redirect_descriptors(result_write, output_write);
  set_limits(settings);
  trap_denied_calls();
  ::signal(SIGPIPE, SIG_DFL);
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) setup_failed("PR_SET_NO_NEW_PRIVS");
  load_system_call_filter();
}

// Set in the child only. The first of the work and finish_now to claim the result sends it.
bool g_in_child = false;
std::atomic_flag g_result_claimed = ATOMIC_FLAG_INIT;

void send_final(char type, std::string_view payload) {
  if (g_result_claimed.test_and_set()) {
    for (;;) ::pause();  // finish_now is sending its result and ends the process
  }
  write_frame(type, payload);
}

}  // namespace

void run_child(const std::function<std::string()>& work, int result_write, int output_write,
               const Settings& settings) {
  confine_child(result_write, output_write, settings);
  g_in_child = true;
  try {
    const std::string bytes = work();
    send_final(frame_result, bytes);
  } catch (const std::bad_alloc&) {
    send_final(frame_memory, {});
  } catch (const std::exception& e) {
    send_final(frame_exception, e.what());
  } catch (...) {
    send_final(frame_exception, "an exception of unknown type");
  }
  ::_exit(0);
}

}  // namespace rmdp::confinement::detail

namespace rmdp::confinement {

void finish_now(std::string_view bytes) {
  using namespace detail;

  if (!g_in_child) throw std::logic_error("confinement::finish_now called outside confined work");
  if (!g_result_claimed.test_and_set()) write_frame(frame_result, bytes);
  ::_exit(0);
}

}  // namespace rmdp::confinement
