#include "system_call_filter.hpp"

#include <fcntl.h>
#include <sched.h>
#include <seccomp.h>
#include <signal.h>
#include <ucontext.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "result_frames.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"

namespace rmdp::confinement::detail {
namespace {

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

// Programs and processes. Threads (clone with CLONE_THREAD) stay allowed.
void deny_processes(Filter& f) {
  for (int call : {SCMP_SYS(execve), SCMP_SYS(execveat), SCMP_SYS(fork), SCMP_SYS(vfork)})
    f.deny(call);
  // posix_spawn clones with every signal blocked: the trap then kills the child (Failure::denied).
  f.deny(SCMP_SYS(clone), {SCMP_A0(SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0)});
  // clone3 passes its flags in memory the filter cannot read: glibc falls back to clone on ENOSYS.
  f.rule(SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(clone3));
}

// Network (and local sockets: a socket to a daemon would act outside the child).
void deny_sockets(Filter& f) {
  for (int call : {SCMP_SYS(socket), SCMP_SYS(socketpair), SCMP_SYS(connect), SCMP_SYS(bind),
                   SCMP_SYS(listen), SCMP_SYS(accept), SCMP_SYS(accept4)})
    f.deny(call);
}

// Writing files: opening for writing or creating, and every call that changes the file system.
void deny_file_changes(Filter& f) {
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
}

// Other processes: tracing, their memory, their signals, their limits.
void deny_other_processes(Filter& f, scmp_datum_t self) {
  for (int call : {SCMP_SYS(ptrace), SCMP_SYS(process_vm_readv), SCMP_SYS(process_vm_writev),
                   SCMP_SYS(pidfd_open), SCMP_SYS(pidfd_getfd), SCMP_SYS(pidfd_send_signal),
                   SCMP_SYS(tkill), SCMP_SYS(kcmp), SCMP_SYS(setrlimit), SCMP_SYS(setpriority)})
    f.deny(call);
  f.deny(SCMP_SYS(kill), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(tgkill), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(rt_sigqueueinfo), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(rt_tgsigqueueinfo), {SCMP_A0(SCMP_CMP_NE, self)});
  f.deny(SCMP_SYS(prlimit64), {SCMP_A2(SCMP_CMP_NE, 0)});  // reading limits stays allowed
}

// The kernel and the machine.
void deny_kernel(Filter& f) {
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
}

}  // namespace

void trap_denied_calls() {
  struct sigaction action {};
  action.sa_sigaction = on_denied_call;
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&action.sa_mask);
  if (::sigaction(SIGSYS, &action, nullptr) != 0) setup_failed("sigaction(SIGSYS)");
  sigset_t sys;
  sigemptyset(&sys);
  sigaddset(&sys, SIGSYS);
  ::pthread_sigmask(SIG_UNBLOCK, &sys, nullptr);
}

void load_system_call_filter() {
  Filter f(seccomp_init(SCMP_ACT_ALLOW));
  if (f.ctx == nullptr) setup_failed("seccomp_init");
  const auto self = static_cast<scmp_datum_t>(::getpid());
  deny_processes(f);
  deny_sockets(f);
  deny_file_changes(f);
  deny_other_processes(f, self);
  deny_kernel(f);

  if (const int rc = seccomp_load(f.ctx); rc < 0) {
    errno = -rc;
    setup_failed("seccomp_load");
  }
}

}  // namespace rmdp::confinement::detail

namespace rmdp::confinement {

std::string system_call_name(int number) {
  char* name = seccomp_syscall_resolve_num_arch(SCMP_ARCH_NATIVE, number);
  std::string out = name != nullptr ? std::string(name) : "syscall " + std::to_string(number);
  std::free(name);
  return out;
}

}  // namespace rmdp::confinement
