// Fuzz target over the knowledge-base path: consult random text as a kb block, then run a query.
//
// The engine is started once (LLVMFuzzerInitialize) with tight time and stack limits, as a
// domain's kb block would be run, and each input is consulted into one module that is unloaded
// afterwards. An input is "KB TEXT" or "KB TEXT\n?- GOAL": the goal (default `true`) is queried
// in that module. Errors the engine reports (rmdp::Error) are expected; a crash, a sanitizer
// report, a hang past libFuzzer's -timeout or another exception is a finding.
//
// The fuzzer runs Prolog text that may find a way around the sandbox. So that such text cannot run
// programs on the fuzzing machine, a seccomp filter makes execve/execveat fail with EPERM once the
// engine is up, and the process works in a fresh temporary folder (relative paths land there).

#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace {

constexpr std::string_view kModule = "kb_fuzz";
constexpr std::string_view kQueryMark = "\n?- ";

rmdp::kb::QueryOptions limits() {
  rmdp::kb::QueryOptions o;
  o.time_limit = std::chrono::milliseconds(250);
  o.stack_limit_bytes = std::size_t{64} << 20;
  o.max_solutions = 8;
  return o;
}

// execve and execveat fail with EPERM from now on (this process and its children).
void deny_exec() {
  struct sock_filter filter[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_execve, 2, 0),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_execveat, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)),
  };
  struct sock_fprog program = {static_cast<unsigned short>(sizeof filter / sizeof filter[0]),
                               filter};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 ||
      prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) != 0) {
    std::perror("fuzz_kb: cannot install the seccomp filter");
    std::abort();
  }
}

char scratch[] = "/tmp/rmdp-fuzz-kb-XXXXXX";

void remove_scratch_folder() {
  std::error_code ignored;
  std::filesystem::remove_all(scratch, ignored);
}

void enter_scratch_folder() {
  if (mkdtemp(scratch) == nullptr || chdir(scratch) != 0) {
    std::perror("fuzz_kb: cannot enter a temporary folder");
    std::abort();
  }
  std::atexit(remove_scratch_folder);
}

}  // namespace

// The sanitizers' symbolizer is a separate program, started on first use: start it before exec is
// denied, so that reports and libFuzzer's coverage messages stay readable.
extern "C" void __sanitizer_symbolize_pc(void* pc, const char* format, char* out, std::size_t size)
    __attribute__((weak));

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  enter_scratch_folder();
  rmdp::kb::EngineOptions options;
  options.time_limit = std::chrono::milliseconds(250);
  options.stack_limit_bytes = std::size_t{64} << 20;
  rmdp::kb::Engine::initialise(options);
  if (__sanitizer_symbolize_pc != nullptr) {
    char frame[256];
    __sanitizer_symbolize_pc(reinterpret_cast<void*>(&enter_scratch_folder), "%f", frame,
                             sizeof frame);
  }
  deny_exec();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t mark = input.find(kQueryMark);
  const std::string_view kb_text = input.substr(0, mark);
  const std::string goal = mark == std::string_view::npos
                               ? std::string("true")
                               : std::string(input.substr(mark + kQueryMark.size()));
  rmdp::kb::Engine& engine = rmdp::kb::Engine::instance();
  const rmdp::kb::QueryOptions opts = limits();
  try {
    (void)engine.consult(kModule, kb_text, "fuzz-input.pl", 1, opts);
  } catch (const rmdp::Error&) {
    // Rejected text: the query still runs against whatever the module holds (nothing).
  }
  try {
    (void)engine.query_all(kModule, goal, opts);
  } catch (const rmdp::Error&) {
  }
  try {
    engine.unload(kModule);
  } catch (const rmdp::Error&) {
  }
  return 0;
}
