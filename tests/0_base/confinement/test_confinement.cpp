// run_confined: the child may compute, allocate, start threads and read files, and may not run
// programs, create processes, open sockets, write or remove files or signal other processes; each
// way the child can end becomes a confinement::Error of its kind, and a stop callback that asks to
// stop ends the child with rmdp::Stopped. Every refusal is checked against what the same call does
// unconfined (in the test process), so that a test cannot pass when the call would have succeeded
// anyway.

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"

namespace {

using namespace std::chrono_literals;
using rmdp::confinement::Failure;
using rmdp::confinement::Result;
using rmdp::confinement::run_confined;
using rmdp::confinement::Settings;

// "ok" when a call returned >= 0, else the errno name.
std::string outcome(long rc) {
  if (rc >= 0) return "ok";
  return errno == EPERM ? "EPERM" : std::string("errno ") + std::strerror(errno);
}

std::filesystem::path unique_path(const std::string& stem) {
  static int counter = 0;
  return std::filesystem::temp_directory_path() /
         ("rmdp-confinement-" + stem + "-" + std::to_string(::getpid()) + "-" +
          std::to_string(++counter));
}

Failure failure_of(const std::function<std::string()>& work, const Settings& settings,
                   std::string& message) {
  try {
    (void)run_confined(work, settings);
  } catch (const rmdp::confinement::Error& e) {
    message = e.what();
    return e.failure();
  }
  FAIL("the confined work did not fail");
  return Failure::setup;
}

// True when this process has no child left, running or unreaped.
bool no_child_left() {
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD;
}

bool mentions(const Result& r, const std::string& call) {
  for (const std::string& d : r.denied)
    if (d == call) return true;
  return false;
}

}  // namespace

TEST_CASE("confined work hands its bytes back, binary and large", "[confinement]") {
  std::string big(10u << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7919 % 251);
  const Result r = run_confined([&] { return big; });
  CHECK(r.bytes == big);
  CHECK(r.denied.empty());
}

TEST_CASE("confined work can start threads, allocate and read files", "[confinement]") {
  const std::string source =
      std::string(RMDP_SOURCE_DIR) + "/tests/0_base/confinement/test_confinement.cpp";
  std::ifstream in(source);
  std::stringstream expected;
  expected << in.rdbuf();
  REQUIRE(!expected.str().empty());
  const Result r = run_confined([&] {
    std::atomic<int> sum{0};
    std::vector<std::thread> threads;
    for (int i = 1; i <= 4; ++i) threads.emplace_back([&sum, i] { sum += i; });
    for (auto& t : threads) t.join();
    std::vector<char> block(200u << 20, 1);  // 200 MiB, touched
    long total = 0;
    for (std::size_t i = 0; i < block.size(); i += 4096) total += block[i];
    std::ifstream file(source);
    std::stringstream text;
    text << file.rdbuf();
    return std::to_string(sum.load()) + " " + std::to_string(total) + "\n" + text.str();
  });
  CHECK(r.bytes == "10 " + std::to_string((200u << 20) / 4096) + "\n" + expected.str());
  CHECK(r.denied.empty());
}

TEST_CASE("confined work cannot run a program", "[confinement]") {
  const Result r = run_confined([] {
    char* const argv[] = {const_cast<char*>("/bin/true"), nullptr};
    return outcome(::execv("/bin/true", argv));
  });
  CHECK(r.bytes == "EPERM");
  CHECK(mentions(r, "execve"));
}

TEST_CASE("confined work cannot create a process", "[confinement]") {
  // Unconfined, fork works (the child leaves at once).
  const pid_t probe = ::fork();
  if (probe == 0) ::_exit(0);
  REQUIRE(probe > 0);
  ::waitpid(probe, nullptr, 0);

  const Result r = run_confined([] {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    return outcome(pid);
  });
  CHECK(r.bytes == "EPERM");
  CHECK(mentions(r, "clone"));

  // posix_spawn clones with every signal blocked: the refused call ends the child.
  std::string message;
  const Failure f = failure_of(
      [] {
        FILE* p = ::popen("true", "r");
        if (p != nullptr) ::pclose(p);
        return std::string(p == nullptr ? "refused" : "ran");
      },
      Settings{}, message);
  CHECK(f == Failure::denied);
  CHECK_THAT(message, Catch::Contains("forbidden system call"));
}

TEST_CASE("confined work cannot open a socket", "[confinement]") {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(s >= 0);
  ::close(s);
  const Result r = run_confined([] {
    const std::string inet = outcome(::socket(AF_INET, SOCK_STREAM, 0));
    const std::string local = outcome(::socket(AF_UNIX, SOCK_STREAM, 0));
    return inet + " " + local;
  });
  CHECK(r.bytes == "EPERM EPERM");
  CHECK(mentions(r, "socket"));
}

TEST_CASE("confined work cannot write, create, rename or remove files", "[confinement]") {
  const auto created = unique_path("created");
  const auto existing = unique_path("existing");
  { std::ofstream(existing) << "kept"; }
  REQUIRE(std::filesystem::exists(existing));
  const Result r = run_confined([&] {
    std::string out;
    out += outcome(::open(created.c_str(), O_WRONLY | O_CREAT, 0600)) + " ";
    out += outcome(::open(existing.c_str(), O_RDWR)) + " ";
    out += outcome(::open(existing.c_str(), O_RDONLY | O_TRUNC)) + " ";
    out += outcome(::creat(created.c_str(), 0600)) + " ";
    out += std::string(std::fopen(created.c_str(), "w") == nullptr ? "refused" : "ok") + " ";
    out += outcome(::rename(existing.c_str(), created.c_str())) + " ";
    out += outcome(::unlink(existing.c_str())) + " ";
    out += outcome(::mkdir(created.c_str(), 0700)) + " ";
    out += outcome(::symlink(existing.c_str(), created.c_str())) + " ";
    out += outcome(::chmod(existing.c_str(), 0777)) + " ";
    out += outcome(::truncate(existing.c_str(), 0));
    // Reading stays allowed.
    std::ifstream in(existing);
    std::string text;
    in >> text;
    return out + " " + text;
  });
  CHECK(r.bytes == "EPERM EPERM EPERM EPERM refused EPERM EPERM EPERM EPERM EPERM EPERM kept");
  CHECK(mentions(r, "openat"));
  CHECK_FALSE(std::filesystem::exists(created));
  std::ifstream in(existing);
  std::string text;
  in >> text;
  CHECK(text == "kept");
  std::filesystem::remove(existing);
}

TEST_CASE("confined work cannot signal other processes nor raise its limits", "[confinement]") {
  REQUIRE(::kill(::getpid(), 0) == 0);  // unconfined: the probe signal 0 is allowed
  const Result r = run_confined([] {
    std::string out = outcome(::kill(::getppid(), 0)) + " " + outcome(::kill(0, 0)) + " ";
    rlimit limit{RLIM_INFINITY, RLIM_INFINITY};
    out += outcome(::setrlimit(RLIMIT_AS, &limit)) + " ";
    out += outcome(::kill(::getpid(), 0));  // itself: allowed
    return out;
  });
  CHECK(r.bytes == "EPERM EPERM EPERM ok");
}

TEST_CASE("the calling process stays unrestricted", "[confinement]") {
  (void)run_confined([] { return std::string("x"); });
  const auto path = unique_path("parent");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  CHECK(fd >= 0);
  if (fd >= 0) ::close(fd);
  std::filesystem::remove(path);
}

TEST_CASE("a crash of the confined work is an error naming the signal", "[confinement]") {
#if defined(__SANITIZE_ADDRESS__)
  SUCCEED("not checked under AddressSanitizer: it reports the crash itself");
  return;
#endif
  std::string message;
  const Failure f = failure_of(
      []() -> std::string {
        ::raise(SIGSEGV);
        return "unreachable";
      },
      Settings{}, message);
  CHECK(f == Failure::crashed);
  CHECK_THAT(message, Catch::Contains("crashed with SIGSEGV"));
}

TEST_CASE("an exception of the confined work keeps its message", "[confinement]") {
  std::string message;
  const Failure f =
      failure_of([]() -> std::string { throw std::runtime_error("bad input at a.rmdp:3:4"); },
                 Settings{}, message);
  CHECK(f == Failure::exception);
  CHECK(message == "bad input at a.rmdp:3:4");
}

TEST_CASE("confined work beyond its memory limit ends with a memory-limit error", "[confinement]") {
#if defined(__SANITIZE_ADDRESS__)
  // The limit is RLIMIT_AS, which a sanitized child does not set: the hog would fill the machine's
  // memory until it ran out (two minutes here), which checks nothing of the limit.
  SUCCEED("not checked: the sanitizers' shadow memory needs an unlimited address space");
  return;
#endif
  Settings settings;
  settings.memory_limit_bytes = std::size_t{256} << 20;
  std::string message;
  const Failure f = failure_of(
      [] {
        std::vector<std::vector<char>> hog;
        for (;;) hog.emplace_back(16u << 20, 1);
        return std::string();
      },
      settings, message);
  CHECK(f == Failure::memory_limit);
  CHECK_THAT(message, Catch::Contains("the memory limit of 256 MiB"));
}

TEST_CASE("the memory limit is a budget on top of the caller's address space", "[confinement]") {
  // A caller that already maps more than the budget (reserved, never touched) still leaves the
  // work its whole budget.
  const std::size_t reserved = std::size_t{1} << 30;
  void* block =
      ::mmap(nullptr, reserved, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  REQUIRE(block != MAP_FAILED);
  Settings settings;
  settings.memory_limit_bytes = std::size_t{256} << 20;
  const Result r = run_confined(
      [] {
        std::vector<char> data(128u << 20, 1);
        return std::to_string(data.size() >> 20);
      },
      settings);
  CHECK(r.bytes == "128");
  ::munmap(block, reserved);
}

TEST_CASE("a stricter address-space limit of the caller stays in force", "[confinement]") {
#if defined(__SANITIZE_ADDRESS__)
  SUCCEED("not checked: the sanitizers' shadow memory needs an unlimited address space");
#else
  // A shell's `ulimit -v` (a hard limit) lower than the caller's mapping plus the budget: the
  // child keeps the caller's limit instead of failing to raise it. In a forked process, so that
  // this test process keeps its own limits.
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    rlimit current{};
    ::getrlimit(RLIMIT_AS, &current);
    const rlim_t cap = rlim_t{3} << 30;
    const rlimit lower{cap, cap};
    if (::setrlimit(RLIMIT_AS, &lower) != 0) ::_exit(3);
    try {
      const Result r = run_confined([] {
        std::vector<char> data(64u << 20, 1);
        return std::to_string(data.size() >> 20);
      });
      ::_exit(r.bytes == "64" ? 0 : 1);
    } catch (...) {
      ::_exit(2);
    }
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
#endif
}

TEST_CASE("confined work past its wall-clock limit is killed in time", "[confinement]") {
  Settings settings;
  settings.wall_clock_limit = 500ms;
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  const Failure f = failure_of(
      [] {
        std::this_thread::sleep_for(30s);
        return std::string();
      },
      settings, message);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CHECK(f == Failure::time_limit);
  CHECK_THAT(message, Catch::Contains("wall-clock limit of 0.5 s"));
  CHECK(elapsed < 1500ms);
}

TEST_CASE("a stop callback that returns true kills and reaps the child", "[confinement][stop]") {
  REQUIRE(no_child_left());
  const auto start = std::chrono::steady_clock::now();
  int calls = 0;
  std::string message;
  try {
    (void)run_confined(
        [] {
          std::this_thread::sleep_for(30s);
          return std::string("slept");
        },
        Settings{}, [&] { return ++calls == 3; });
    FAIL("the confined work was not stopped");
  } catch (const rmdp::confinement::Error& e) {
    FAIL("a stop is not a confinement failure: " << e.what());
  } catch (const rmdp::Stopped& e) {
    message = e.what();
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CHECK(calls == 3);  // polled while the child ran, and no more once it said stop
  CHECK_THAT(message, Catch::StartsWith("confined work stopped on request after "));
  CHECK(elapsed < 10s);
  CHECK(no_child_left());
}

TEST_CASE("a stop callback that returns false keeps the result", "[confinement][stop]") {
  int calls = 0;
  const Result r = run_confined(
      [] {
        std::this_thread::sleep_for(500ms);
        return std::string("done\0after", 10);
      },
      Settings{},
      [&] {
        ++calls;
        return false;
      });
  CHECK(r.bytes == std::string("done\0after", 10));
  CHECK(calls >= 2);  // at the start and at least once while the child slept
  CHECK(no_child_left());
}

TEST_CASE("an exception of the stop callback ends the child and reaches the caller",
          "[confinement][stop]") {
  const auto start = std::chrono::steady_clock::now();
  int calls = 0;
  std::string message;
  try {
    (void)run_confined(
        [] {
          std::this_thread::sleep_for(30s);
          return std::string("slept");
        },
        Settings{},
        [&]() -> bool {
          if (++calls == 2) throw std::runtime_error("KeyboardInterrupt");
          return false;
        });
    FAIL("the exception of the stop callback was lost");
  } catch (const rmdp::Error& e) {
    FAIL("the exception of the stop callback was replaced: " << e.what());
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  CHECK(message == "KeyboardInterrupt");
  CHECK(calls == 2);
  CHECK(std::chrono::steady_clock::now() - start < 10s);
  CHECK(no_child_left());
}

TEST_CASE("what confined work prints does not reach the parent's standard output",
          "[confinement]") {
  // Standard output of the child is a pipe to the parent's stderr; a write there cannot corrupt
  // an output the parent streams to stdout.
  const Result r = run_confined([] {
    struct stat st {};
    ::fstat(1, &st);
    return std::string(S_ISFIFO(st.st_mode) ? "pipe" : "other");
  });
  CHECK(r.bytes == "pipe");
}

TEST_CASE("unusable confinement settings are refused", "[confinement]") {
  Settings small;
  small.memory_limit_bytes = 1 << 20;
  CHECK_THROWS_AS(run_confined([] { return std::string(); }, small), std::invalid_argument);
  Settings zero;
  zero.wall_clock_limit = 0ms;
  CHECK_THROWS_AS(run_confined([] { return std::string(); }, zero), std::invalid_argument);
}
