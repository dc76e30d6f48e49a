// Tests for the limits and robustness of the rmdp::kb engine: memory that must not grow per
// query, nesting that must not crash, a watchdog backstop, and limits that are refused when
// invalid (Catch2 2.13).
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"
#include "support/test_support.hpp"
#include "support/watched_engine.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;
using rmdp::test::expect_throw;
using rmdp::test::watchdog_grace;
using rmdp::test::watchdog_reports;
using rmdp::test::watched_engine;

namespace {

// Resident set size of this process in KiB (Linux).
long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;
}

}  // namespace

TEST_CASE("computed outcome terms do not leak per state query", "[limits][memory]") {
  Engine& e = watched_engine();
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
#if !defined(__SANITIZE_ADDRESS__)  // its quarantine holds freed memory back on purpose
  CHECK(growth < 32 * 1024);
#endif
}

namespace {

// Prolog text nested `n` levels deep in one of several shapes.
std::string nested(const std::string& shape, std::size_t n) {
  std::string s;
  s.reserve(4 * n + 8);
  if (shape == "parentheses") {
    s.append(n, '(').append("a").append(n, ')');
  } else if (shape == "compound") {
    for (std::size_t i = 0; i < n; ++i) s += "f(";
    s.append("a").append(n, ')');
  } else if (shape == "list") {
    s.append(n, '[').append(n, ']');
  } else if (shape == "operator chain") {  // 1+1+...+1 nests to the left
    s = "1";
    for (std::size_t i = 0; i < n; ++i) s += "+1";
  } else {  // prefix operators: - - ... - 1
    for (std::size_t i = 0; i < n; ++i) s += "- ";
    s += "1";
  }
  return s;
}

const std::vector<std::string> kShapes{"parentheses", "compound", "list", "operator chain",
                                       "prefix operators"};

}  // namespace

TEST_CASE("deeply nested text is refused with a location, never a crash", "[limits][nesting]") {
  Engine& e = watched_engine();
  e.consult("kb_nesting", "p(_).\n", "nesting.pl");
  for (const std::size_t n : {std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    for (const std::string& shape : kShapes) {
      INFO(shape << ", " << n << " levels");
      const std::string t = nested(shape, n);
      // Before the limit, each of these overflowed the C stack of libswipl (SIGSEGV) from about
      // 15,000 levels on (brackets, when read) or 75,000 (operator chains, when compiled).
      auto err = expect_throw<QueryError>([&] { (void)e.query_all("kb_nesting", "X = " + t); });
      CHECK(err.kind() == ErrorKind::syntax);
      CHECK(err.where().file == "<query>");
      CHECK_THAT(err.what(), Contains("nested more than 1,000 levels deep"));

      err = expect_throw<QueryError>([&] { (void)e.prepare("kb_nesting", "p(" + t + ")"); });
      CHECK_THAT(err.what(), Contains("nested more than 1,000 levels deep"));

      // a fact after two lines of a block that starts at line 10 of its file
      auto cerr = expect_throw<ConsultError>(
          [&] { (void)e.consult("kb_nesting_fact", "a.\nb.\nq(" + t + ").\n", "deep.rmdp", 10); });
      CHECK(cerr.kind() == ErrorKind::syntax);
      CHECK(cerr.where().file == "deep.rmdp");
      CHECK(cerr.where().line == 12);
      CHECK_THAT(cerr.what(), Contains("nested more than 1,000 levels deep"));

      cerr = expect_throw<ConsultError>([&] {
        (void)e.consult("kb_nesting_directive", "\n:- X = " + t + ", p(X).\n", "deep.pl");
      });
      CHECK(cerr.where().line == 2);
      CHECK_THAT(cerr.what(), Contains("nested more than 1,000 levels deep"));
    }
  }
  // The engine is still usable, and text within the limit is read.
  for (const std::string& shape : kShapes) {
    INFO(shape);
    CHECK(e.succeeds("kb_nesting", "X = " + nested(shape, 900)));
  }
  // Brackets inside quoted text, comments and character codes do not count.
  const std::string brackets(5000, '(');
  e.consult("kb_nesting_quoted",
            "s('" + brackets + "'). t(\"" + brackets + "\").\n% " + brackets + "\n/* " + brackets +
                " */\nc(0'(). d(0'\\'). e(0''').\n",
            "quoted.pl");
  CHECK(e.succeeds("kb_nesting_quoted", "s(A), atom_length(A, 5000), c(0'()"));
  // A list of 10^5 elements is one level, not 10^5.
  std::string long_list = "L = [a";
  for (int i = 0; i < 100000; ++i) long_list += ",a";
  CHECK(e.succeeds("kb_nesting", long_list + "], length(L, 100001)"));
}

TEST_CASE("a query that does not stop after its time limit is reported to on_unresponsive",
          "[limits][time]") {
  using clock = std::chrono::steady_clock;
  Engine& e = watched_engine();
  // powm/3 with 30,000-bit operands is one GMP call of a few seconds (the sandbox bounds the size
  // of powers, not the work of a modular power): Prolog sees the watchdog's signal only after it.
  e.consult("kb_unresponsive", "power(N, X) :- B is 2^N + 7, M is 2^N + 1, X is powm(3, B, M).\n",
            "unresponsive.pl");
  QueryOptions lim;
  lim.time_limit = 200ms;
  const auto reported_before = [] {
    std::lock_guard lock(watchdog_reports().mu);
    return watchdog_reports().diagnostics.size();
  };
  const std::size_t before = reported_before();
  const auto start = clock::now();
  auto err = expect_throw<LimitExceeded>(
      [&] { (void)e.succeeds("kb_unresponsive", "power(30000, _)", lim); });
  CHECK(err.kind() == ErrorKind::time_limit);
  {
    std::lock_guard lock(watchdog_reports().mu);
    REQUIRE(watchdog_reports().diagnostics.size() == before + 1);  // once per query
    const Diagnostic& d = watchdog_reports().diagnostics.back();
    CHECK(d.kind == ErrorKind::time_limit);
    CHECK(d.where.file == "unresponsive.pl");
    CHECK_THAT(d.message, Contains("time limit of 0.2 s exceeded in `power(30000, _)`"));
    CHECK_THAT(d.message, Contains("has not stopped 0.3 s later"));
    // within limit + grace + 1 s of slack
    CHECK(watchdog_reports().times.back() - start < 200ms + watchdog_grace + 1s);
    CHECK(watchdog_reports().times.back() - start >= 200ms + watchdog_grace);
  }

  // A goal directive is reported with its line.  (The consult fails with ConsultError, or with
  // LimitExceeded when the watchdog's abort arrives before the directive's own time-limit error.)
  const auto cerr = expect_throw<Error>([&] {
    (void)e.consult("kb_unresponsive_directive",
                    "ok.\n\n:- B is 2^30000 + 7, M is 2^30000 + 1, X is powm(3, B, M), X > 0.\n",
                    "directive.pl", 1, lim);
  });
  CHECK(cerr.kind() == ErrorKind::time_limit);
  {
    std::lock_guard lock(watchdog_reports().mu);
    REQUIRE(watchdog_reports().diagnostics.size() == before + 2);
    const Diagnostic& d = watchdog_reports().diagnostics.back();
    CHECK(d.where.file == "directive.pl");
    CHECK(d.where.line == 3);
    CHECK_THAT(d.message, Contains("in a directive"));
  }

  // A query that stops at its limit, or within it, is not reported.
  e.consult("kb_unresponsive_loop", "spin :- spin.\n", "loop.pl");
  (void)expect_throw<LimitExceeded>([&] { (void)e.succeeds("kb_unresponsive_loop", "spin", lim); });
  CHECK(e.succeeds("kb_unresponsive", "power(10, X), integer(X)", lim));
  std::this_thread::sleep_for(200ms + watchdog_grace + 100ms);
  std::lock_guard lock(watchdog_reports().mu);
  CHECK(watchdog_reports().diagnostics.size() == before + 2);
}

TEST_CASE("invalid per-query limits are refused by every call", "[limits][options]") {
  // Per query: 0 turns the time limit off, negative and huge values are refused by every call.
  Engine& e = watched_engine();
  e.declare_dynamic("kb_options", {"at/1"});
  e.consult("kb_options", "p.\n", "options.pl");
  QueryOptions off;
  off.time_limit = 0ms;
  CHECK(e.succeeds("kb_options", "p", off));
  std::vector<QueryOptions> invalid(4);
  invalid[0].time_limit = -1ms;
  invalid[1].time_limit = kMaxTimeLimit * 2;
  invalid[2].stack_limit_bytes = 0;
  invalid[3].stack_limit_bytes = std::numeric_limits<std::size_t>::max() / 2;
  PreparedQuery prepared = e.prepare("kb_options", "p");
  StateQuery state = e.state_query("kb_options", {"at/1"}, {"p/0"});
  for (const QueryOptions& o : invalid) {
    CHECK_THROWS_AS(validate(o), std::invalid_argument);
    CHECK_THROWS_AS(e.succeeds("kb_options", "p", o), std::invalid_argument);
    CHECK_THROWS_AS(prepared.succeeds({}, o), std::invalid_argument);
    CHECK_THROWS_AS(state.evaluate({}, o), std::invalid_argument);
    CHECK_THROWS_AS(e.consult("kb_options2", "q.\n", "o.pl", 1, o), std::invalid_argument);
  }
  CHECK(e.succeeds("kb_options", "p"));
}

TEST_CASE("abort/0 in a knowledge base is not reported as a time limit", "[limits][time]") {
  Engine& e = watched_engine();
  // abort/0 throws the same exception the watchdog uses to end a goal that intercepts the time
  // limit; the sandbox refuses it, in a clause and in a query, and neither is a time-limit error.
  try {
    (void)e.consult("kb_abort", "stop :- abort.\nok.\n", "abort.pl");
    FAIL("a clause calling abort/0 was accepted");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK(err.kind() != ErrorKind::time_limit);
    CHECK_THAT(err.what(), Contains("abort/0") && !Contains("time limit"));
  }
  e.consult("kb_abort", "ok.\n", "abort.pl");
  try {
    (void)e.succeeds("kb_abort", "ok, abort");
    FAIL("abort/0 did not end the query");
  } catch (const LimitExceeded& err) {
    FAIL("reported as a limit: " << err.what());
  } catch (const QueryError& err) {
    INFO(err.what());
    CHECK(err.kind() != ErrorKind::time_limit);
    CHECK_THAT(err.what(), Contains("abort/0") && !Contains("time limit"));
  }
  CHECK(e.succeeds("kb_abort", "ok"));
}

TEST_CASE("table space is bounded by the stack limit", "[limits][memory]") {
  Engine& e = watched_engine();
  e.consult("kb_tables", "ok.\n", "tables.pl");
  const Solutions s = e.query_all("kb_tables", "current_prolog_flag(table_space, T)");
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "T").as_integer() == static_cast<std::int64_t>(e.options().stack_limit_bytes));
}
