// compile_file_confined: the same domain and task as an in-process compile, the same errors with
// the same types and messages, limits that end in clear errors, and, with the Prolog sandbox
// switched off (a test-only engine option), a knowledge base that runs a shell command, creates a
// process, connects a socket or writes a file fails under the confinement although the same
// domain does all of that when compiled unconfined.
//
// This program never starts Prolog itself: the confined compile refuses to run from a process
// that has. Anything compiled in-process for comparison runs in a plain forked child.

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plain_child.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "support/domain_text.hpp"
#include "task_dump.hpp"

using namespace rmdp;
namespace fs = std::filesystem;

namespace {

std::string in_process_dump(const std::string& path, const kb::EngineOptions& engine = {}) {
  return test::in_plain_child([&] {
    kb::Engine::initialise(engine);
    const domain::Domain d = domain::load_domain(path);
    return test::dump(d) + test::dump(domain::compile(d));
  });
}

std::vector<fs::path> shipped_domains() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(std::string(RMDP_SOURCE_DIR) + "/domains"))
    if (entry.path().extension() == ".rmdp") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

fs::path marker(const std::string& what) {
  return fs::temp_directory_path() /
         ("rmdp-pwned-" + what + "-" + std::to_string(::getpid()) + "-" +
          std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
}

// The corridor with a directive in its knowledge base.
std::string corridor_running(const std::string& directive) {
  return test::corridor_with("kb {|\n", "kb {|\n:- " + directive + ".\n");
}

domain::ConfinedCompileSettings without_sandbox() {
  domain::ConfinedCompileSettings s;
  s.engine.check_sandbox = false;
  return s;
}

}  // namespace

TEST_CASE("a confined compile gives the in-process domain and task on every shipped domain",
          "[confined]") {
  const auto paths = shipped_domains();
  REQUIRE(paths.size() >= 3);
  for (const auto& path : paths) {
    INFO(path.string());
    const domain::CompiledFile confined = domain::compile_file_confined(path.string());
    CHECK(test::dump(confined.domain) + test::dump(confined.task) ==
          in_process_dump(path.string()));
    CHECK(confined.compile_seconds > 0.0);
  }
  CHECK_FALSE(kb::Engine::prolog_initialised());  // the parent never started Prolog
}

TEST_CASE("a confined compile keeps the task assignment", "[confined]") {
  const auto path = test::write_domain("confined-task", test::corridor_domain()).string();
  const domain::CompiledFile f = domain::compile_file_confined(path, {{"goal", "3"}});
  REQUIRE(f.task.parameters.size() == 1);
  CHECK(f.task.parameters.front() == std::pair<std::string, std::string>("goal", "3"));
  try {
    domain::compile_file_confined(path, {{"nogoal", "3"}});
    FAIL("no error");
  } catch (const domain::TaskParameterError& e) {
    CHECK(e.parameter() == "nogoal");
    CHECK(e.value() == "3");
    CHECK_THAT(e.problem(), Catch::StartsWith("the domain 'corridor' has no task parameter"));
  }
}

TEST_CASE("errors of a confined compile keep their type, file, line and column", "[confined]") {
  const auto syntax = test::write_domain("confined-syntax",
                                         test::corridor_with("fluent at(cell);", "fluent at(cell)"))
                          .string();
  CHECK_THROWS_AS(domain::compile_file_confined(syntax), dsl::SyntaxError);
  const std::string syntax_message = what_of([&] { domain::compile_file_confined(syntax); });
  CHECK(syntax_message ==
        test::in_plain_child([&] { return what_of([&] { domain::load_domain(syntax); }); }));
  CHECK_THAT(syntax_message, Catch::StartsWith(syntax + ":5:1: error: expected"));

  const auto semantic =
      test::write_domain("confined-semantic", test::corridor_with("add at(N);", "add at(N, N);"))
          .string();
  CHECK_THROWS_AS(domain::compile_file_confined(semantic), domain::DomainError);
  CHECK(what_of([&] { domain::compile_file_confined(semantic); }) ==
        test::in_plain_child([&] { return what_of([&] { domain::load_domain(semantic); }); }));

  const auto prolog =
      test::write_domain("confined-prolog", test::corridor_with("D =< 1.", "D =< 1 foo.")).string();
  CHECK_THROWS_AS(domain::compile_file_confined(prolog), kb::Error);
  const std::string prolog_message = what_of([&] { domain::compile_file_confined(prolog); });
  CHECK(prolog_message == test::in_plain_child([&] {
          kb::Engine::instance();
          return what_of([&] { domain::compile(domain::load_domain(prolog)); });
        }));
  CHECK_THAT(prolog_message, Catch::StartsWith(prolog + ":"));
}

TEST_CASE("a query past its time limit is a limit error under confinement", "[confined]") {
  const auto path =
      test::write_domain("confined-loop",
                         test::corridor_with("D =< 1.", "D =< 1, loop.\nloop :- loop."))
          .string();
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(300);
  CHECK_THROWS_AS(domain::compile_file_confined(path, {}, options), kb::LimitExceeded);
}

TEST_CASE("a query that does not stop at its time limit ends the confined compile in time",
          "[confined]") {
  // One GMP call of minutes (10^6 squarings of a 10^6-bit number): Prolog notices its time limit
  // only after it. The watchdog's
  // hard deadline (limit + grace) ends the child with the query's time-limit error.
  const auto path = test::write_domain(
                        "confined-unresponsive",
                        test::corridor_with(
                            "D =< 1.", "D =< 1, M is 1 << 1000000, X is powm(3, M, M + 1), X > 0."))
                        .string();
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(200);
  domain::ConfinedCompileSettings settings;
  settings.engine.unresponsive_after = std::chrono::milliseconds(300);
  const auto start = std::chrono::steady_clock::now();
  try {
    domain::compile_file_confined(path, {}, options, settings);
    FAIL("no error");
  } catch (const kb::LimitExceeded& e) {
    CHECK(e.kind() == kb::ErrorKind::time_limit);
    CHECK_THAT(e.what(), Catch::StartsWith(path + ":"));
    CHECK_THAT(e.what(), Catch::Contains("has not stopped 0.3 s later"));
  }
  CHECK(std::chrono::steady_clock::now() - start <
        std::chrono::milliseconds(200 + 300 + 1000 + 1000));
}

TEST_CASE("a confined compile past its wall-clock limit is killed in time", "[confined]") {
  // A per-query limit larger than the whole compile's: the confinement ends it.
  const auto path =
      test::write_domain("confined-wall",
                         test::corridor_with("D =< 1.", "D =< 1, loop.\nloop :- loop."))
          .string();
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(60000);
  domain::ConfinedCompileSettings settings;
  settings.confinement.wall_clock_limit = std::chrono::milliseconds(1500);
  const auto start = std::chrono::steady_clock::now();
  try {
    domain::compile_file_confined(path, {}, options, settings);
    FAIL("no error");
  } catch (const confinement::Error& e) {
    CHECK(e.failure() == confinement::Failure::time_limit);
    CHECK_THAT(e.what(), Catch::StartsWith(path + ": error: "));
    CHECK_THAT(e.what(), Catch::Contains("wall-clock limit of 1.5 s"));
  }
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::milliseconds(2500));
}

TEST_CASE("a knowledge base beyond the memory budget ends with an error naming the budget",
          "[confined]") {
#if defined(__SANITIZE_ADDRESS__)
  SUCCEED("not checked under AddressSanitizer: its shadow memory rules out an address-space limit");
  return;
#endif
  // Clauses live outside Prolog's stacks: only the operating-system limit stops them.
  const auto path =
      test::write_domain(
          "confined-budget",
          corridor_running(
              "dynamic(junk/3).\n:- forall(between(1, 100000000, X), assertz(junk(X, X, X)))"))
          .string();
  domain::CompileOptions options;
  options.time_limit = std::chrono::milliseconds(60000);
  domain::ConfinedCompileSettings settings = without_sandbox();
  settings.confinement.memory_limit_bytes = std::size_t{256} << 20;
  try {
    domain::compile_file_confined(path, {}, options, settings);
    FAIL("no error");
  } catch (const confinement::Error& e) {
    CHECK(e.failure() == confinement::Failure::memory_limit);
    CHECK_THAT(e.what(), Catch::StartsWith(path + ": error: "));
    CHECK_THAT(e.what(), Catch::Contains("memory limit of 256 MiB"));
  }
}

TEST_CASE("Prolog's stack limit is kept within the memory budget", "[confined]") {
  const auto path =
      test::write_domain(
          "confined-stack",
          test::corridor_with("D =< 1.", "D =< 1, length(L, 200000000), maplist(=(x), L)."))
          .string();
  domain::ConfinedCompileSettings settings;
  settings.confinement.memory_limit_bytes = std::size_t{256} << 20;
  settings.engine.stack_limit_bytes = std::size_t{8} << 30;
  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, settings); });
  CHECK_THAT(message, Catch::Contains("stack limit of 128.0 MB exceeded"));
}

TEST_CASE("a confined compile refuses to start from a process running Prolog", "[confined]") {
  const auto path = test::write_domain("confined-live", test::corridor_domain()).string();
  const std::string out = test::in_plain_child([&] {
    kb::Engine::instance();
    return what_of([&] { domain::compile_file_confined(path); });
  });
  CHECK_THAT(out, Catch::Contains("already running"));
}

// ------------------------------------------------------------ escapes

// abort/0 raises the exception the time-limit watchdog also uses; the sandbox refuses it, so only
// an engine without the sandbox reaches it: it must be reported as abort/0, not as an internal
// error of the engine, nor as a time limit.
TEST_CASE("without the Prolog sandbox, abort/0 in KB code is reported as abort/0",
          "[confined][abort]") {
  const auto path = test::write_domain("abort-directive", corridor_running("abort")).string();
  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, without_sandbox()); });
  INFO(message);
  CHECK_THAT(message, Catch::Contains("abort/0 was called"));
  CHECK_THAT(message, !Catch::Contains("internal error") && !Catch::Contains("time limit"));
}

TEST_CASE("without the Prolog sandbox, a shell command is still refused under confinement",
          "[confined][escape]") {
  const fs::path file = marker("shell");
  const auto path =
      test::write_domain("escape-shell", corridor_running("shell('touch " + file.string() + "')"))
          .string();
  kb::EngineOptions engine;
  engine.check_sandbox = false;
  (void)in_process_dump(path, engine);
  REQUIRE(fs::exists(file));  // unconfined, the command ran: the test can fail
  fs::remove(file);

  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, without_sandbox()); });
  CHECK_FALSE(fs::exists(file));
  CHECK_THAT(message, Catch::StartsWith(path + ":"));
  INFO(message);
}

TEST_CASE("without the Prolog sandbox, process creation is still refused under confinement",
          "[confined][escape]") {
  const fs::path file = marker("process");
  const auto path =
      test::write_domain("escape-process",
                         corridor_running("process:process_create(path(touch), ['" + file.string() +
                                          "'], [process(P)]), "
                                          "process:process_wait(P, _)"))
          .string();
  kb::EngineOptions engine;
  engine.check_sandbox = false;
  (void)in_process_dump(path, engine);
  REQUIRE(fs::exists(file));
  fs::remove(file);

  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, without_sandbox()); });
  CHECK_FALSE(fs::exists(file));
  CHECK_THAT(message, Catch::StartsWith(path + ":"));
  INFO(message);
}

TEST_CASE("without the Prolog sandbox, a network connection is still refused under confinement",
          "[confined][escape]") {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(listener >= 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
  REQUIRE(::listen(listener, 8) == 0);
  socklen_t length = sizeof address;
  REQUIRE(::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length) == 0);
  const int port = ntohs(address.sin_port);
  auto connections = [&] {
    int n = 0;
    pollfd p{listener, POLLIN, 0};
    while (::poll(&p, 1, 0) == 1) {
      const int c = ::accept(listener, nullptr, nullptr);
      if (c < 0) break;
      ::close(c);
      ++n;
    }
    return n;
  };
  const auto path =
      test::write_domain("escape-socket",
                         corridor_running("socket:tcp_connect('127.0.0.1':" + std::to_string(port) +
                                          ", S, []), close(S)"))
          .string();
  kb::EngineOptions engine;
  engine.check_sandbox = false;
  (void)in_process_dump(path, engine);
  REQUIRE(connections() == 1);  // unconfined, the knowledge base connected

  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, without_sandbox()); });
  CHECK(connections() == 0);
  CHECK_THAT(message, Catch::StartsWith(path + ":"));
  CHECK_THAT(message, Catch::Contains("socket"));
  INFO(message);
  ::close(listener);
}

TEST_CASE("without the Prolog sandbox, writing a file is still refused under confinement",
          "[confined][escape]") {
  const fs::path file = marker("open");
  const auto path =
      test::write_domain("escape-open", corridor_running("open('" + file.string() +
                                                         "', write, S), write(S, x), close(S)"))
          .string();
  kb::EngineOptions engine;
  engine.check_sandbox = false;
  (void)in_process_dump(path, engine);
  REQUIRE(fs::exists(file));
  fs::remove(file);

  const std::string message =
      what_of([&] { domain::compile_file_confined(path, {}, {}, without_sandbox()); });
  CHECK_FALSE(fs::exists(file));
  CHECK_THAT(message, Catch::StartsWith(path + ":"));
  CHECK_THAT(message, Catch::Contains("openat"));
  INFO(message);
}
