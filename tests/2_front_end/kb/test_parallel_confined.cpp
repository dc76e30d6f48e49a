// Engine::parallel inside a confined child (rmdp::confinement): the system-call filter lets the
// workers' threads start, and their stacks and Prolog engines fit in the child's memory limit.
// This program never starts Prolog itself: a process must not fork a live engine (Catch2 2.13).
#include <catch2/catch.hpp>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/0_base/confinement/confinement.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;
namespace confinement = rmdp::confinement;

namespace {

constexpr int kStates = 400;

// In the child: a chain of 100 nodes, state i = at(n<i % 100>); each state's derived atoms, one
// line per state, from `threads` workers (1: the engine's own thread only).
std::string evaluate_states(std::size_t threads) {
  Engine& e = Engine::instance();
  std::string kb;
  for (int i = 0; i < 100; ++i)
    kb += "e(n" + std::to_string(i) + ", n" + std::to_string((i * 7 + 3) % 100) + ").\n";
  kb += "next(Y) :- at(X), e(X, Y).\nnext2(Z) :- at(X), e(X, Y), e(Y, Z).\n";
  e.declare_thread_local("kb_conf", {"at/1"});
  e.consult("kb_conf", kb, "conf.pl");
  std::vector<std::string> lines(kStates);
  e.parallel(threads, [&](std::size_t w) {
    StateQuery q = e.state_query("kb_conf", {"at/1"}, {"next/1", "next2/1"});
    for (std::size_t i = w; i < kStates; i += threads) {
      const std::vector<GroundAtom> s{{e.symbol("at"), {e.symbol("n" + std::to_string(i % 100))}}};
      for (const GroundAtom& a : q.evaluate(s)) lines[i] += e.to_string(a) + " ";
    }
  });
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

confinement::Settings settings(std::size_t memory_mib) {
  confinement::Settings s;
  s.memory_limit_bytes = memory_mib << 20;
  s.wall_clock_limit = 120s;
  return s;
}

}  // namespace

TEST_CASE("parallel state queries run inside the confined child", "[parallel][confinement]") {
  const std::string sequential =
      confinement::run_confined([] { return evaluate_states(1); }, settings(4096)).bytes;
  REQUIRE(sequential.size() > static_cast<std::size_t>(kStates) * 10);
  CHECK_THAT(sequential, Contains("next(n10)"));  // state 1: e(n1, n10)
  for (const std::size_t threads : {std::size_t{2}, std::size_t{4}}) {
    INFO(threads << " threads");
    const confinement::Result r =
        confinement::run_confined([threads] { return evaluate_states(threads); }, settings(4096));
    CHECK(r.denied.empty());
    CHECK(r.bytes == sequential);
  }
  // four workers (glibc's malloc arenas and thread stacks included) fit in a small limit
  const confinement::Result small =
      confinement::run_confined([] { return evaluate_states(4); }, settings(512));
  CHECK(small.bytes == sequential);
}

TEST_CASE("the time limit fires in a worker inside the confined child", "[parallel][confinement]") {
  const confinement::Result r = confinement::run_confined(
      [] {
        Engine& e = Engine::instance();
        e.consult("kb_conf_loop", "p :- p.\nok.\n", "cloop.pl");
        QueryOptions lim;
        lim.time_limit = 200ms;
        std::vector<std::string> what(2);
        e.parallel(2, [&](std::size_t w) {
          try {
            (void)e.succeeds("kb_conf_loop", "p", lim);
          } catch (const LimitExceeded& err) {
            if (err.kind() == ErrorKind::time_limit) what[w] = "time limit";
          }
          if (!e.succeeds("kb_conf_loop", "ok")) what[w] += ", unusable";
        });
        return what[0] + "|" + what[1];
      },
      settings(1024));
  CHECK(r.bytes == "time limit|time limit");
}
