// Tests for the limits and robustness of the rmdp::kb engine: memory that must not grow per
// query, nesting that must not crash, a watchdog backstop, and limits that are refused when
// invalid (Catch2 2.13).
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "rmdp/kb/engine.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

Engine& engine() {
  return Engine::instance();
}

// Resident set size of this process in KiB (Linux).
long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;
}

}  // namespace

TEST_CASE("computed outcome terms do not leak per state query", "[limits][memory]") {
  Engine& e = engine();
  e.declare_dynamic("kb_computed", {"at/1"});
  e.consult("kb_computed", R"PL(
outcome(o(X, 0.5, [a, b], f(Y))) :- at(X), Y is X + 1.
outcome(p(1.5, "text", g(h(k)))).
)PL",
            "computed.pl");
  StateQuery q = e.state_query("kb_computed", {"at/1"}, {"outcome/1"});
  const Symbol at = e.symbol("at");
  std::vector<GroundAtom> atoms;
  std::vector<Value> terms;
  long after_warmup = 0;
  constexpr int kQueries = 200000;
  for (int i = 0; i < kQueries; ++i) {
    const GroundAtom state{at, {Constant::integer(i)}};
    q.evaluate(std::span<const GroundAtom>(&state, 1), atoms, terms);
    if (i == 10000) after_warmup = resident_kib();
  }
  // Every query converts five compound names: before the fix each left a string buffer behind
  // (about 3.7 KB per query here) and libswipl aborted the process after about 150,000 queries.
  REQUIRE(terms.size() == 2);
  CHECK(terms[0].to_string() == R"(outcome(p(1.5, "text", g(h(k)))))");
  CHECK(terms[1].to_string() == "outcome(o(199999, 0.5, [a, b], f(200000)))");
  const long growth = resident_kib() - after_warmup;
  INFO("resident set grew by " << growth << " KiB between query 10,000 and " << kQueries);
  CHECK(growth < 32 * 1024);
}
