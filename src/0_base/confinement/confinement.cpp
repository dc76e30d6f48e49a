// The confined child (resource limits, seccomp filter, result frames) and the parent that waits for
// it with a deadline and turns every way the child can end into a confinement::Error.

#include "rmdp/0_base/confinement/confinement.hpp"

#include <fcntl.h>
#include <poll.h>
#include <seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <ucontext.h>
#include <unistd.h>

#include <sched.h>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rmdp::confinement {
namespace {

// File descriptors of the child: 0 = /dev/null, 1 and 2 = the output pipe, 3 = the result pipe.
constexpr int result_fd = 3;

// Frames on the result pipe: a type byte, an 8-byte little-endian length, the payload.
enum Frame : char {
  frame_result = 'R',     // the work's bytes
  frame_exception = 'X',  // what() of an exception the work threw
  frame_memory = 'M',     // std::bad_alloc
  frame_denied = 'D',     // a refused system call: its number, 4 bytes
  frame_setup = 'S',      // the confinement could not be set up: a message
};

constexpr std::size_t frame_header = 9;
constexpr std::size_t max_forwarded_output = std::size_t{1} << 20;
constexpr std::size_t max_denials = 16;

void put_header(char* out, char type, std::uint64_t length) {
  out[0] = type;
  for (int i = 0; i < 8; ++i) out[1 + i] = static_cast<char>((length >> (8 * i)) & 0xff);
}

// Async-signal-safe: used from the SIGSYS handler and after std::bad_alloc.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void write_frame(char type, std::string_view payload) {
  char header[frame_header];
  put_header(header, type, payload.size());
  write_all(result_fd, header, sizeof header);
  write_all(result_fd, payload.data(), payload.size());
}

// ------------------------------------------------------------------ child

// A refused call is trapped (SIGSYS) rather than failed silently, so that the parent can name it
// in the error; the handler makes the call return -EPERM and lets the work go on.
void on_denied_call(int, siginfo_t* info, void* context) {
  const int saved = errno;
  char frame[frame_header + 4];
  put_header(frame, frame_denied, 4);
  const auto number = static_cast<std::uint32_t>(info->si_syscall);
  for (int i = 0; i < 4; ++i)
    frame[frame_header + i] = static_cast<char>((number >> (8 * i)) & 0xff);
  write_all(result_fd, frame, sizeof frame);  // one write below PIPE_BUF: never interleaved
  auto* uc = static_cast<ucontext_t*>(context);
#if defined(__x86_64__)
  uc->uc_mcontext.gregs[REG_RAX] = -EPERM;
#elif defined(__aarch64__)
  uc->uc_mcontext.regs[0] = static_cast<unsigned long long>(-EPERM);
#else
#error "confinement: set the return register of a trapped system call for this architecture"
#endif
  errno = saved;
}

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

[[noreturn]] void setup_failed(const std::string& what) {
  write_frame(frame_setup, what + ": " + std::strerror(errno));
  ::_exit(125);
}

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

struct Filter {
  scmp_filter_ctx ctx;
  explicit Filter(scmp_filter_ctx c) : ctx(c) {}
  ~Filter() { seccomp_release(ctx); }
  Filter(const Filter&) = delete;
  Filter& operator=(const Filter&) = delete;

  void rule(std::uint32_t action, int call, std::initializer_list<scmp_arg_cmp> args = {}) {
    const int rc =
        seccomp_rule_add_array(ctx, action, call, static_cast<unsigned>(args.size()), args.begin());
    if (rc < 0) {
      errno = -rc;
      char* name = seccomp_syscall_resolve_num_arch(SCMP_ARCH_NATIVE, call);
      const std::string label = name != nullptr ? name : std::to_string(call);
      std::free(name);
      setup_failed("seccomp rule for " + label);
    }
  }
  void deny(int call, std::initializer_list<scmp_arg_cmp> args = {}) {
    rule(SCMP_ACT_TRAP, call, args);
  }
};

void load_filter() {
  Filter f(seccomp_init(SCMP_ACT_ALLOW));
  if (f.ctx == nullptr) setup_failed("seccomp_init");
  const auto self = static_cast<scmp_datum_t>(::getpid());

  // Programs and processes. Threads (clone with CLONE_THREAD) stay allowed.
  for (int call : {SCMP_SYS(execve), SCMP_SYS(execveat), SCMP_SYS(fork), SCMP_SYS(vfork)})
    f.deny(call);
  // posix_spawn clones with every signal blocked: the trap then kills the child (Failure::denied).
  f.deny(SCMP_SYS(clone), {SCMP_A0(SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0)});
  // clone3 passes its flags in memory the filter cannot read: glibc falls back to clone on ENOSYS.
  f.rule(SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(clone3));

  // Network (and local sockets: a socket to a daemon would act outside the child).
  for (int call : {SCMP_SYS(socket), SCMP_SYS(socketpair), SCMP_SYS(connect), SCMP_SYS(bind),
                   SCMP_SYS(listen), SCMP_SYS(accept), SCMP_SYS(accept4)})
    f.deny(call);

  // Writing files: opening for writing or creating, and every call that changes the file system.
  for (const scmp_datum_t flag : {scmp_datum_t{O_WRONLY}, scmp_datum_t{O_RDWR},
                                  scmp_datum_t{O_CREAT}, scmp_datum_t{O_TRUNC}}) {
    f.deny(SCMP_SYS(open), {SCMP_A1(SCMP_CMP_MASKED_EQ, flag, flag)});
    f.deny(SCMP_SYS(openat), {SCMP_A2(SCMP_CMP_MASKED_EQ, flag, flag)});
  }
  f.rule(SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(openat2));  // flags in memory; glibc does not need it
  for (int call : {SCMP_SYS(creat),        SCMP_SYS(open_by_handle_at),
                   SCMP_SYS(rename),       SCMP_SYS(renameat),
                   SCMP_SYS(renameat2),    SCMP_SYS(unlink),
                   SCMP_SYS(unlinkat),     SCMP_SYS(mkdir),
                   SCMP_SYS(mkdirat),      SCMP_SYS(rmdir),
                   SCMP_SYS(mknod),        SCMP_SYS(mknodat),
                   SCMP_SYS(symlink),      SCMP_SYS(symlinkat),
                   SCMP_SYS(link),         SCMP_SYS(linkat),
                   SCMP_SYS(chmod),        SCMP_SYS(fchmod),
                   SCMP_SYS(fchmodat),     SCMP_SYS(chown),
                   SCMP_SYS(fchown),       SCMP_SYS(lchown),
                   SCMP_SYS(fchownat),     SCMP_SYS(truncate),
                   SCMP_SYS(ftruncate),    SCMP_SYS(fallocate),
                   SCMP_SYS(utime),        SCMP_SYS(utimes),
                   SCMP_SYS(utimensat),    SCMP_SYS(futimesat),
                   SCMP_SYS(setxattr),     SCMP_SYS(lsetxattr),
                   SCMP_SYS(fsetxattr),    SCMP_SYS(removexattr),
                   SCMP_SYS(lremovexattr), SCMP_SYS(fremovexattr),
                   SCMP_SYS(mount),        SCMP_SYS(umount2),
                   SCMP_SYS(pivot_root),   SCMP_SYS(chroot),
                   SCMP_SYS(swapon),       SCMP_SYS(swapoff),
                   SCMP_SYS(acct),         SCMP_SYS(quotactl),
                   SCMP_SYS(mq_open),      SCMP_SYS(mq_unlink),
                   SCMP_SYS(shmget),       SCMP_SYS(msgget),
                   SCMP_SYS(semget)})
    f.deny(call);

  // Other processes: tracing, their memory, their signals, their limits.
  for (int call : {SCMP_SYS(ptrace), SCMP_SYS(process_vm_readv), SCMP_SYS(process_vm_writev),
                   SCMP_SYS(pidfd_open), SCMP_SYS(pidfd_getfd), SCMP_SYS(pidfd_send_signal),
                   SCMP_SYS(tkill), SCMP_SYS(kcmp), SCMP_SYS(setrlimit), SCMP_SYS(setpriority)})
    f.deny(call);
  f.deny(SCMP_SYS(kill), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(tgkill), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(rt_sigqueueinfo), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(rt_tgsigqueueinfo), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(prlimit64), {SCMP_A2(SCMP_CMP_NE, 0)});  // reading limits stays allowed

  // The kernel and the machine.
  for (int call : {SCMP_SYS(reboot),
                   SCMP_SYS(sethostname),
                   SCMP_SYS(setdomainname),
                   SCMP_SYS(init_module),
                   SCMP_SYS(finit_module),
                   SCMP_SYS(delete_module),
                   SCMP_SYS(kexec_load),
                   SCMP_SYS(kexec_file_load),
                   SCMP_SYS(bpf),
                   SCMP_SYS(perf_event_open),
                   SCMP_SYS(unshare),
                   SCMP_SYS(setns),
                   SCMP_SYS(keyctl),
                   SCMP_SYS(add_key),
                   SCMP_SYS(request_key),
                   SCMP_SYS(userfaultfd),
                   SCMP_SYS(io_uring_setup),
                   SCMP_SYS(io_uring_enter),
                   SCMP_SYS(io_uring_register),
                   SCMP_SYS(settimeofday),
                   SCMP_SYS(clock_settime),
                   SCMP_SYS(adjtimex),
                   SCMP_SYS(clock_adjtime),
                   SCMP_SYS(iopl),
                   SCMP_SYS(ioperm),
                   SCMP_SYS(fanotify_init),
                   SCMP_SYS(name_to_handle_at)})
    f.deny(call);

  if (const int rc = seccomp_load(f.ctx); rc < 0) {
    errno = -rc;
    setup_failed("seccomp_load");
  }
}

// Everything between fork and the work: descriptors, limits, the SIGSYS handler, the filter.
void confine_child(int result_write, int output_write, const Settings& settings) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the child never outlives a killed parent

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

  struct sigaction action {};
  action.sa_sigaction = on_denied_call;
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&action.sa_mask);
  if (::sigaction(SIGSYS, &action, nullptr) != 0) setup_failed("sigaction(SIGSYS)");
  sigset_t sys;
  sigemptyset(&sys);
  sigaddset(&sys, SIGSYS);
  ::pthread_sigmask(SIG_UNBLOCK, &sys, nullptr);
  ::signal(SIGPIPE, SIG_DFL);

  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) setup_failed("PR_SET_NO_NEW_PRIVS");
  load_filter();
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

[[noreturn]] void run_child(const std::function<std::string()>& work, int result_write,
                            int output_write, const Settings& settings) {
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

// ----------------------------------------------------------------- parent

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

struct Parsed {
  char type = 0;  // 0: no final frame
  std::string payload;
  std::vector<std::string> denied;
};

Parsed parse_frames(const std::string& bytes) {
  Parsed out;
  std::size_t at = 0;
  while (bytes.size() - at >= frame_header) {
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i)
      length |= std::uint64_t{static_cast<unsigned char>(bytes[at + 1 + i])} << (8 * i);
    if (bytes.size() - at - frame_header < length) break;  // cut short: the child died writing
    const char type = bytes[at];
    const std::string_view payload(bytes.data() + at + frame_header, length);
    at += frame_header + length;
    if (type == frame_denied && length == 4) {
      std::uint32_t number = 0;
      for (int i = 0; i < 4; ++i)
        number |= std::uint32_t{static_cast<unsigned char>(payload[i])} << (8 * i);
      if (out.denied.size() < max_denials)
        out.denied.push_back(system_call_name(static_cast<int>(number)));
    } else {
      out.type = type;
      out.payload = std::string(payload);
    }
  }
  return out;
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

}  // namespace

void finish_now(std::string_view bytes) {
  if (!g_in_child) throw std::logic_error("confinement::finish_now called outside confined work");
  if (!g_result_claimed.test_and_set()) write_frame(frame_result, bytes);
  ::_exit(0);
}

std::string system_call_name(int number) {
  char* name = seccomp_syscall_resolve_num_arch(SCMP_ARCH_NATIVE, number);
  std::string out = name != nullptr ? std::string(name) : "syscall " + std::to_string(number);
  std::free(name);
  return out;
}

Result run_confined(const std::function<std::string()>& work, const Settings& settings) {
  using Clock = std::chrono::steady_clock;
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

  // A pidfd tells when the child has ended even if a descriptor of its pipes leaked elsewhere.
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  const auto deadline = start + settings.wall_clock_limit;
  std::string bytes, forwarded;
  bool bytes_overflow = false, output_overflow = false, result_open = true, output_open = true;
  bool exited = false, timed_out = false;
  int status = 0;
  rusage usage{};
  const std::size_t result_cap = settings.memory_limit_bytes + 64;
  auto forward = [&] {
    if (settings.forward_output && !forwarded.empty())
      write_all(2, forwarded.data(), forwarded.size());
    forwarded.clear();
  };
  while (!exited) {
    const auto now = Clock::now();
    if (now >= deadline) {
      timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd fds[3];
    nfds_t n = 0;
    if (result_open) fds[n++] = {result.read, POLLIN, 0};
    if (output_open) fds[n++] = {output.read, POLLIN, 0};
    if (pidfd >= 0) fds[n++] = {pidfd, POLLIN, 0};
    auto wait = std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count();
    if (pidfd < 0) wait = std::min<decltype(wait)>(wait, 20);
    ::poll(fds, n, static_cast<int>(std::min<decltype(wait)>(wait, 1000 * 60)));
    if (result_open) result_open = drain(result.read, bytes, result_cap, bytes_overflow);
    if (output_open) {
      bool ignored = false;
      output_open = drain(output.read, forwarded, max_forwarded_output, ignored);
      output_overflow = output_overflow || ignored;
      forward();
    }
    if (bytes_overflow) {
      ::kill(pid, SIGKILL);
      break;
    }
    const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
    // ECHILD: the process ignores SIGCHLD and the kernel reaped the child; its frames still tell.
    if (w == pid || (w < 0 && errno == ECHILD)) exited = true;
  }
  if (!exited) {
    while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
    }
  }
  if (pidfd >= 0) ::close(pidfd);
  // What the child wrote before it ended is all in the pipes now.
  if (result_open) drain(result.read, bytes, result_cap, bytes_overflow);
  if (output_open) {
    bool ignored = false;
    drain(output.read, forwarded, max_forwarded_output, ignored);
    forward();
  }

  Parsed parsed = parse_frames(bytes);
  const std::string refused =
      parsed.denied.empty()
          ? ""
          : "; the confinement refused the system call(s) " + denied_list(parsed.denied);
  const std::size_t peak = static_cast<std::size_t>(usage.ru_maxrss) * 1024;
  const std::string budget = "the memory limit of " + mib(settings.memory_limit_bytes);

  if (timed_out)
    throw Error(Failure::time_limit, "confined work exceeded the wall-clock limit of " +
                                         seconds(settings.wall_clock_limit) + " and was killed" +
                                         refused);
  if (bytes_overflow)
    throw Error(Failure::memory_limit,
                "confined work returned more than " + budget + " and was killed");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU ||
        (sig == SIGKILL &&
         usage.ru_utime.tv_sec + usage.ru_stime.tv_sec >=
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
  switch (parsed.type) {
    case frame_result:
      return Result{std::move(parsed.payload), std::move(parsed.denied), peak};
    case frame_memory:
      throw Error(Failure::memory_limit,
                  "confined work ran out of " + budget + " (peak " + mib(peak) + ")");
    case frame_exception:
      throw Error(Failure::exception, parsed.payload + refused);
    case frame_setup:
      throw Error(Failure::setup, "confinement could not be set up: " + parsed.payload);
    default:
      break;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  throw Error(Failure::crashed, "confined work ended (exit status " + std::to_string(code) +
                                    ") without a result" + refused);
}

}  // namespace rmdp::confinement
