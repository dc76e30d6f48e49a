#pragma once
// Operating-system confinement of untrusted work: run a function in a forked child process that may
// compute and read files but not run programs, create processes, open network sockets or write
// files, under a memory budget and a wall-clock limit, and hand its result back as bytes.
//
// The child (Linux only):
//  - has stdin on /dev/null and stdout/stderr on a pipe that the parent copies to its own stderr,
//    so that nothing the work prints can land in an output file the parent writes to stdout;
//  - keeps no other file descriptor of the parent except the result pipe;
//  - runs under resource limits: address space = inherited + Settings::memory_limit_bytes, CPU time
//  = the
//    wall-clock limit plus two seconds (a backstop), file size 0 (no regular file can grow), no
//    core dumps, 256 open files (the address-space limit is left out in sanitizer builds);
//  - sets PR_SET_NO_NEW_PRIVS, then loads a seccomp filter that refuses (the call fails with
//    EPERM, and Result::denied names it) execve/execveat, fork/vfork and clone without
//    CLONE_THREAD (threads keep working; clone3 answers ENOSYS so that glibc falls back to clone),
//    sockets, opening files for writing or creating (open/openat with O_WRONLY, O_RDWR, O_CREAT,
//    O_TRUNC; creat; openat2 answers ENOSYS), rename, unlink, mkdir, rmdir, link, symlink, mknod,
//    chmod, chown, truncate, utimes and extended attributes, ptrace and access to other processes'
//    memory, signals to other processes, raising resource limits, mount, modules, bpf, io_uring,
//    namespaces, keyrings, System V IPC and clock changes. Reading files works.
//
//    A refused call is trapped (SIGSYS) to learn its name; a thread that made it with SIGSYS
//    blocked (posix_spawn blocks every signal) is killed instead, reported as Failure::denied.
//
// Forking: the child runs only the given function, then leaves with _exit (no atexit handlers, no
// destructors of the parent's objects). Other threads of the parent do not exist in the child; a
// lock one of them held at the fork stays locked there. glibc's malloc is fork-safe, so the work
// may allocate; it must not use a library whose state another parent thread may hold locked (e.g.
// an embedded Prolog engine already started in the parent). A child that blocks on such a lock is
// ended by the wall-clock limit, never left hanging.
//
// The parent's process is never restricted: confinement applies to the child only.

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::confinement {

struct Settings {
  /// Memory budget of the work, bytes: the child's address space (RLIMIT_AS) may grow by this much
  /// beyond what it inherited from the calling process. Must be at least 64 MiB.
  std::size_t memory_limit_bytes = std::size_t{4} << 30;
  /// Wall-clock limit of the whole work; the child is killed (SIGKILL) past it.
  std::chrono::milliseconds wall_clock_limit{std::chrono::hours(1)};
  /// Copy what the child writes to stdout/stderr to the parent's stderr (at most 1 MiB).
  bool forward_output = true;
};

/// Why confined work did not produce a result.
enum class Failure {
  crashed,       ///< ended by a signal (other than the limits below)
  memory_limit,  ///< ran out of Settings::memory_limit_bytes
  time_limit,    ///< ran past Settings::wall_clock_limit (or its CPU-time backstop)
  denied,        ///< killed by the confinement for a forbidden system call
  exception,     ///< the work threw; message() is what() of the exception
  setup,         ///< the confinement could not be set up (fork, pipe, seccomp)
};

/// Confined work that failed. what() says what happened in terms of the settings.
class Error : public rmdp::Error {
 public:
  Error(Failure failure, const std::string& message) : rmdp::Error(message), failure_(failure) {}
  Failure failure() const noexcept { return failure_; }

 private:
  Failure failure_;
};

/// What the child handed back.
struct Result {
  std::string bytes;                ///< the work's return value
  std::vector<std::string> denied;  ///< system calls the confinement refused, in order, at most 16
  std::size_t peak_memory_bytes = 0;  ///< the child's peak resident memory
};

/// Runs `work` in a confined child process and returns its result. Throws confinement::Error when
/// the child crashed, exceeded a limit, or `work` threw (an exception's what() is kept); throws
/// std::invalid_argument for unusable settings. Blocks the calling thread until the child has
/// ended.
///
/// `stop` (may be empty) is called on the calling thread while it waits for the child: once at
/// the start and then every 100 ms. When it returns true the child is killed (SIGKILL) and reaped,
/// and rmdp::Stopped is thrown ("confined work stopped on request after 1.2 s"); an exception it
/// throws is thrown again once the child has been killed and reaped. The child never sees it: it
/// is how a caller stops work that cannot look at the caller's memory.
Result run_confined(const std::function<std::string()>& work, const Settings& settings = {},
                    const std::function<bool()>& stop = {});

/// From inside confined work, on any thread: hand `bytes` back as the work's result and end the
/// child at once, without waiting for the work's other threads. For a watchdog that must stop work
/// which cannot interrupt itself. Throws std::logic_error outside a confined child.
[[noreturn]] void finish_now(std::string_view bytes);

/// "execve" for a system call number of this architecture ("syscall 1234" when unknown).
std::string system_call_name(int number);

}  // namespace rmdp::confinement
