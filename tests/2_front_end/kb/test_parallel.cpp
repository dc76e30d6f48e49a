// Tests for rmdp::kb::Engine::parallel and thread-local fluents: several Prolog engines, one per
// thread, under the same sandbox and limits as the engine's own thread (Catch2 2.13).
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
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
using rmdp::test::watchdog_reports;
using rmdp::test::watched_engine;

namespace {

// A grid of 12 x 12 cells as atoms c_X_Y, walls and keys; fluents at/1 and holding/1.
void consult_grid(Engine& e, std::string_view module) {
  std::string kb;
  const auto cell = [](int x, int y) { return "c_" + std::to_string(x) + "_" + std::to_string(y); };
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 12; ++y) {
      kb += "xy(" + cell(x, y) + ", " + std::to_string(x) + ", " + std::to_string(y) + ").\n";
      if (x + 1 < 12) kb += "adj(" + cell(x, y) + ", " + cell(x + 1, y) + ").\n";
      if (x > 0) kb += "adj(" + cell(x, y) + ", " + cell(x - 1, y) + ").\n";
      if (y + 1 < 12) kb += "adj(" + cell(x, y) + ", " + cell(x, y + 1) + ").\n";
      if (y > 0) kb += "adj(" + cell(x, y) + ", " + cell(x, y - 1) + ").\n";
    }
  kb +=
      "wall(c_5_5). wall(c_6_5). wall(c_3_7).\n"
      "key_at(k1, c_2_2). key_at(k2, c_9_9).\n"
      "can_move(D) :- at(C), adj(C, D), \\+ wall(D).\n"
      "can_pick(K) :- at(C), key_at(K, C), \\+ holding(K).\n"
      "carrying(N) :- aggregate_all(count, holding(_), N).\n"
      "pos(X, Y) :- at(C), xy(C, X, Y).\n";
  e.declare_thread_local(module, {"at/1", "holding/1"});
  e.consult(module, kb, "grid.pl");
}

// The state with the agent at cell i of the grid, holding k1 when i is odd.
std::vector<GroundAtom> grid_state(Engine& e, int i) {
  const int x = i % 12, y = (i / 12) % 12;
  std::vector<GroundAtom> s{
      {e.symbol("at"), {e.symbol("c_" + std::to_string(x) + "_" + std::to_string(y))}}};
  if (i % 2 == 1) s.push_back({e.symbol("holding"), {e.symbol("k1")}});
  if (i % 3 == 0) s.push_back({e.symbol("holding"), {e.symbol("k2")}});
  return s;
}

const std::vector<std::string> kDerived = {"can_move/1", "can_pick/1", "carrying/1", "pos/2"};

}  // namespace

TEST_CASE("parallel state queries over thread-local fluents agree with sequential ones",
          "[parallel][state]") {
  Engine& e = watched_engine();
  consult_grid(e, "kb_par_grid");
  constexpr int kStates = 600;  // each state several times, in different workers
  std::vector<std::vector<GroundAtom>> sequential(kStates);
  {
    StateQuery q = e.state_query("kb_par_grid", {"at/1", "holding/1"}, kDerived);
    for (int i = 0; i < kStates; ++i) sequential[i] = q.evaluate(grid_state(e, i % 144));
  }
  // the states differ: a wrong answer cannot pass by being the same for all
  CHECK(sequential[0] != sequential[1]);
  CHECK(sequential[13] != sequential[14]);
  for (const std::size_t threads : {std::size_t{2}, std::size_t{4}}) {
    INFO(threads << " threads");
    std::vector<std::vector<GroundAtom>> parallel(kStates);
    std::vector<int> done_by(threads, 0);
    e.parallel(threads, [&](std::size_t w) {
      StateQuery q = e.state_query("kb_par_grid", {"at/1", "holding/1"}, kDerived);
      std::vector<GroundAtom> out;
      for (int i = static_cast<int>(w); i < kStates; i += static_cast<int>(threads)) {
        q.evaluate(grid_state(e, i % 144), out);
        parallel[i] = out;
        ++done_by[w];
      }
    });
    for (int i = 0; i < kStates; ++i) {
      INFO("state " << i);
      REQUIRE(parallel[i] == sequential[i]);
    }
    for (std::size_t w = 0; w < threads; ++w) CHECK(done_by[w] > 0);
  }
  // a worker's fluents are its own: the engine's thread sees none of them afterwards
  CHECK_FALSE(e.succeeds("kb_par_grid", "at(_)"));
}

TEST_CASE("every thread sees only the fluents it asserted", "[parallel][state]") {
  Engine& e = watched_engine();
  e.declare_thread_local("kb_par_own", {"f/1"});
  e.consult("kb_par_own", "count(N) :- aggregate_all(count, f(_), N).\nfirst(X) :- f(X), !.\n",
            "own.pl");
  // Each worker evaluates its own state while every other worker holds its own asserted: with
  // shared fluents, counts would add up across workers.
  constexpr std::size_t kThreads = 4;
  std::atomic<std::size_t> ready{0};
  std::vector<std::vector<GroundAtom>> seen(kThreads);
  e.parallel(kThreads, [&](std::size_t w) {
    StateQuery q = e.state_query("kb_par_own", {"f/1"}, {"count/1", "first/1"});
    std::vector<GroundAtom> state;
    for (std::size_t k = 0; k <= w; ++k)
      state.push_back({e.symbol("f"), {Constant::integer(static_cast<std::int64_t>(100 * w + k))}});
    for (int round = 0; round < 50; ++round) {
      q.evaluate(state, seen[w]);
      if (round == 0) ++ready;
    }
  });
  for (std::size_t w = 0; w < kThreads; ++w) {
    INFO("worker " << w);
    REQUIRE(seen[w].size() == 2);
    CHECK(seen[w][0].args.at(0).as_integer() == static_cast<std::int64_t>(w + 1));    // count
    CHECK(seen[w][1].args.at(0).as_integer() == static_cast<std::int64_t>(100 * w));  // first
  }
}

TEST_CASE("prepared and ad-hoc queries run in workers", "[parallel][query]") {
  Engine& e = watched_engine();
  e.consult("kb_par_q", "sq(X, Y) :- Y is X * X.\nnum(N) :- between(1, 50, N).\n", "q.pl");
  constexpr std::size_t kThreads = 3;
  std::vector<std::int64_t> sums(kThreads, 0);
  std::vector<std::size_t> rows(kThreads, 0);
  e.parallel(kThreads, [&](std::size_t w) {
    PreparedQuery q = e.prepare("kb_par_q", "sq(X, Y)", {"X"});
    for (int i = 1; i <= 200; ++i) {
      const Value x = Value::integer(i + static_cast<int>(w));
      sums[w] += q.all(std::span<const Value>(&x, 1)).at(0, "Y").as_integer();
    }
    rows[w] = e.query_all("kb_par_q", "num(N)").size();
  });
  for (std::size_t w = 0; w < kThreads; ++w) {
    std::int64_t expected = 0;
    for (int i = 1; i <= 200; ++i) expected += std::int64_t{i + static_cast<int>(w)} * (i + w);
    CHECK(sums[w] == expected);
    CHECK(rows[w] == 50);
  }
}

TEST_CASE("the time limit fires in a worker and is reported as on the engine's thread",
          "[parallel][time]") {
  Engine& e = watched_engine();
  e.consult("kb_par_loop", "p :- p.\nok(yes).\nsneaky :- catch(p, _, true), sneaky.\n", "ploop.pl");
  QueryOptions lim;
  lim.time_limit = 300ms;
  const auto main_err =
      expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_par_loop", "p", lim); });
  std::vector<std::string> messages(3);
  std::vector<bool> usable(3, false);
  std::vector<int> fast_ok(3, 0);
  const auto t0 = std::chrono::steady_clock::now();
  e.parallel(3, [&](std::size_t w) {
    if (w == 0) {  // short queries meanwhile, none of them interrupted
      for (int i = 0; i < 200; ++i) fast_ok[w] += e.succeeds("kb_par_loop", "ok(yes)", lim);
      return;
    }
    const char* goal = w == 1 ? "p" : "sneaky";
    try {
      (void)e.query_all("kb_par_loop", goal, lim);
    } catch (const LimitExceeded& err) {
      if (err.kind() == ErrorKind::time_limit) messages[w] = err.what();
    }
    usable[w] = e.succeeds("kb_par_loop", "ok(yes)");
  });
  CHECK(std::chrono::steady_clock::now() - t0 < 5s);
  CHECK(fast_ok[0] == 200);
  INFO(main_err.what());
  INFO(messages[1]);
  INFO(messages[2]);
  CHECK_THAT(messages[1], Contains("time limit of 0.3 s exceeded") && Contains("`p`"));
  CHECK_THAT(messages[2], Contains("time limit of 0.3 s exceeded") && Contains("sneaky"));
  // the same report as on the engine's thread (unless the worker took the abort path)
  if (messages[1].find("aborted") == std::string::npos) CHECK(messages[1] == main_err.what());
  CHECK(usable[1]);
  CHECK(usable[2]);
}

TEST_CASE("a worker's unresponsive query is reported with its own context", "[parallel][time]") {
  Engine& e = watched_engine();
  e.consult("kb_par_slow", "power(N, X) :- B is 2^N + 7, M is 2^N + 1, X is powm(3, B, M).\n",
            "slow.pl");
  QueryOptions lim;
  lim.time_limit = 200ms;
  std::size_t before = 0;
  {
    std::lock_guard lock(watchdog_reports().mu);
    before = watchdog_reports().diagnostics.size();
  }
  ErrorKind kind = ErrorKind::usage;
  e.parallel(2, [&](std::size_t w) {
    if (w == 0) {
      (void)e.succeeds("kb_par_slow", "power(10, _)");
      return;
    }
    try {
      (void)e.succeeds("kb_par_slow", "power(30000, _)", lim);
    } catch (const LimitExceeded& err) {
      kind = err.kind();
    }
  });
  CHECK(kind == ErrorKind::time_limit);
  std::lock_guard lock(watchdog_reports().mu);
  REQUIRE(watchdog_reports().diagnostics.size() == before + 1);
  const Diagnostic& d = watchdog_reports().diagnostics.back();
  CHECK(d.where.file == "slow.pl");
  CHECK_THAT(d.message, Contains("time limit of 0.2 s exceeded in `power(30000, _)`"));
}

TEST_CASE("the stack limit holds per worker", "[parallel][stack]") {
  Engine& e = watched_engine();
  e.consult("kb_par_grow", "grow(L) :- grow([x|L]).\nok.\n", "grow.pl");
  QueryOptions lim;
  lim.stack_limit_bytes = std::size_t{32} << 20;
  lim.time_limit = 60s;
  std::vector<std::string> errors(2);
  std::vector<bool> usable(2, false);
  e.parallel(2, [&](std::size_t w) {
    try {
      (void)e.succeeds("kb_par_grow", "grow([])", lim);
    } catch (const LimitExceeded& err) {
      if (err.kind() == ErrorKind::stack_limit) errors[w] = err.what();
    }
    usable[w] = e.succeeds("kb_par_grow", "ok");
  });
  for (std::size_t w = 0; w < 2; ++w) {
    INFO("worker " << w);
    CHECK_THAT(errors[w], Contains("stack limit of 32.0 MB exceeded") && Contains("grow/1"));
    CHECK(usable[w]);
  }
  // the engine's default stack limit (512 MB) is the workers' too, not SWI-Prolog's 1 GB
  Solutions s;
  e.parallel(2, [&](std::size_t w) {
    if (w == 1) s = e.query_all("kb_par_grow", "current_prolog_flag(stack_limit, L)");
  });
  // current_prolog_flag is not a KB predicate; the sandbox allows reading flags
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "L").as_integer() == static_cast<std::int64_t>(e.options().stack_limit_bytes));
}

TEST_CASE("an exception in a worker is rethrown after every worker returned",
          "[parallel][errors]") {
  Engine& e = watched_engine();
  constexpr std::size_t kThreads = 4;
  std::vector<std::atomic<bool>> finished(kThreads);
  const auto err = expect_throw<std::runtime_error>([&] {
    e.parallel(kThreads, [&](std::size_t w) {
      if (w == 2 || w == 3) throw std::runtime_error("worker " + std::to_string(w));
      std::this_thread::sleep_for(50ms);  // still running when the others have thrown
      finished[w] = true;
    });
  });
  CHECK(std::string(err.what()) == "worker 2");  // the lowest worker's
  CHECK(finished[0]);
  CHECK(finished[1]);
  // a kb::Error keeps its type across threads
  e.consult("kb_par_err", "bad(X) :- X > 0.\n", "err.pl");
  const auto qerr = expect_throw<QueryError>([&] {
    e.parallel(2, [&](std::size_t w) {
      if (w == 1) (void)e.succeeds("kb_par_err", "bad(_)");
    });
  });
  CHECK(qerr.kind() == ErrorKind::runtime);
  CHECK(e.succeeds("kb_par_err", "true"));  // the engine's thread goes on after parallel
}

TEST_CASE("the sandbox holds in workers", "[parallel][sandbox]") {
  Engine& e = watched_engine();
  e.consult("kb_par_sb", "ok.\n", "sb.pl");
  std::vector<ErrorKind> kinds(2, ErrorKind::usage);
  std::vector<ErrorKind> prepared(2, ErrorKind::usage);
  std::vector<std::string> thread_dependent(2);
  e.parallel(2, [&](std::size_t w) {
    try {  // an answer that would differ between workers
      (void)e.query_all("kb_par_sb", "thread_self(T)");
    } catch (const QueryError& err) {
      if (err.kind() == ErrorKind::sandbox) thread_dependent[w] = err.what();
    }
    try {
      (void)e.query_all("kb_par_sb", "shell('echo unsafe')");
    } catch (const QueryError& err) {
      kinds[w] = err.kind();
    }
    try {
      (void)e.prepare("kb_par_sb", "open('/tmp/x', write, S), close(S)");
    } catch (const QueryError& err) {
      prepared[w] = err.kind();
    }
  });
  for (std::size_t w = 0; w < 2; ++w) {
    CHECK(kinds[w] == ErrorKind::sandbox);
    CHECK(prepared[w] == ErrorKind::sandbox);
    CHECK_THAT(thread_dependent[w], Contains("thread_self/1") && Contains("number of threads"));
  }
  // the same in a knowledge base's rules
  const auto err = expect_throw<ConsultError>(
      [&] { (void)e.consult("kb_par_sb2", "who(T) :- thread_self(T).\n", "sb2.pl"); });
  CHECK(err.kind() == ErrorKind::sandbox);
}

TEST_CASE("the program cannot change while parallel runs", "[parallel][errors]") {
  Engine& e = watched_engine();
  e.consult("kb_par_fixed", "ok.\n", "fixed.pl");
  for (const std::size_t worker : {std::size_t{0}, std::size_t{1}}) {
    INFO("worker " << worker);
    std::vector<std::string> refused;
    std::mutex mu;
    const auto refuse = [&](const char* what, const std::function<void()>& f) {
      try {
        f();
      } catch (const std::logic_error& err) {
        std::lock_guard lock(mu);
        refused.push_back(what);
        CHECK_THAT(err.what(), Contains("not while Engine::parallel runs"));
      }
    };
    e.parallel(2, [&](std::size_t w) {
      if (w != worker) return;
      refuse("consult", [&] { (void)e.consult("kb_par_fixed", "more.\n", "more.pl"); });
      refuse("dynamic", [&] { e.declare_dynamic("kb_par_fixed", {"d/1"}); });
      refuse("thread_local", [&] { e.declare_thread_local("kb_par_fixed", {"t/1"}); });
      refuse("unload", [&] { e.unload("kb_par_fixed"); });
      refuse("parallel", [&] { e.parallel(1, [](std::size_t) {}); });
    });
    CHECK(refused.size() == 5);
  }
  CHECK(e.succeeds("kb_par_fixed", "ok"));
  CHECK_THROWS_AS(e.succeeds("kb_par_fixed", "more"), QueryError);  // never consulted
  CHECK_THROWS_AS(e.parallel(0, [](std::size_t) {}), std::invalid_argument);
}

TEST_CASE("queries are bound to the thread that made them", "[parallel][errors]") {
  Engine& e = watched_engine();
  e.declare_thread_local("kb_par_bound", {"f/1"});
  e.consult("kb_par_bound", "g(X) :- f(X).\n", "bound.pl");
  StateQuery made_here = e.state_query("kb_par_bound", {"f/1"}, {"g/1"});
  PreparedQuery prepared_here = e.prepare("kb_par_bound", "g(X)");
  std::optional<StateQuery> made_in_worker;
  bool refused_state = false, refused_prepared = false;
  e.parallel(2, [&](std::size_t w) {
    if (w != 1) return;
    try {
      (void)made_here.evaluate({});
    } catch (const std::logic_error&) {
      refused_state = true;
    }
    try {
      (void)prepared_here.all();
    } catch (const std::logic_error&) {
      refused_prepared = true;
    }
    made_in_worker = e.state_query("kb_par_bound", {"f/1"}, {"g/1"});
  });
  CHECK(refused_state);
  CHECK(refused_prepared);
  REQUIRE(made_in_worker.has_value());
  CHECK_THROWS_AS(made_in_worker->evaluate({}), std::logic_error);
  // worker 1 runs on the same thread in the next call: what it made is still its own there
  std::vector<bool> usable(3, false);
  e.parallel(3, [&](std::size_t w) {
    try {
      (void)made_in_worker->evaluate({});
      usable[w] = true;
    } catch (const std::logic_error&) {
    }
  });
  CHECK(usable == std::vector<bool>{false, true, false});
  CHECK(made_here.evaluate({}).empty());  // still fine on its own thread
  // and a thread that is no worker at all is refused
  bool refused_outside = false;
  std::thread t([&] {
    try {
      (void)e.symbol("x");
    } catch (const std::logic_error&) {
      refused_outside = true;
    }
  });
  t.join();
  CHECK(refused_outside);
}

TEST_CASE("thread-local fluents keep their kind and cannot be defined by a knowledge base",
          "[parallel][declare]") {
  Engine& e = watched_engine();
  e.declare_dynamic("kb_par_kind", {"d/1"});
  e.declare_thread_local("kb_par_kind", {"t/1"});
  e.declare_thread_local("kb_par_kind", {"t/1"});  // again: fine
  auto err = expect_throw<Error>([&] { e.declare_thread_local("kb_par_kind", {"d/1"}); });
  CHECK(err.kind() == ErrorKind::usage);
  CHECK_THAT(err.what(), Contains("d/1 is already declared dynamic"));
  err = expect_throw<Error>([&] { e.declare_dynamic("kb_par_kind", {"t/1"}); });
  CHECK_THAT(err.what(), Contains("t/1 is already declared thread_local"));
  const auto cerr =
      expect_throw<ConsultError>([&] { (void)e.consult("kb_par_kind", "t(1).\n", "kind.pl"); });
  CHECK_THAT(cerr.what(), Contains("kind.pl:1") && Contains("t/1 is a thread-local fluent"));
  // a directive cannot assert a fluent either
  const auto derr = expect_throw<ConsultError>(
      [&] { (void)e.consult("kb_par_kind", ":- assertz(t(1)).\n", "kind2.pl"); });
  CHECK_THAT(derr.what(), Contains("it is a fluent"));
  // unload empties a thread-local predicate and keeps it declared
  e.unload("kb_par_kind");
  e.declare_thread_local("kb_par_kind", {"t/1"});
  e.consult("kb_par_kind", "u(X) :- t(X).\n", "kind3.pl");
  StateQuery q = e.state_query("kb_par_kind", {"t/1"}, {"u/1"});
  const std::vector<GroundAtom> s{{e.symbol("t"), {Constant::integer(7)}}};
  REQUIRE(q.evaluate(s).size() == 1);
}

TEST_CASE("a state query in parallel needs thread-local fluents", "[parallel][declare]") {
  Engine& e = watched_engine();
  e.declare_dynamic("kb_par_shared", {"s/1"});
  e.declare_thread_local("kb_par_shared", {"l/1"});
  e.consult("kb_par_shared", "g(X) :- s(X).\nh(X) :- l(X).\n", "shared.pl");
  std::vector<std::string> refused(2);
  std::vector<bool> made_local(2, false);
  e.parallel(2, [&](std::size_t w) {
    try {
      (void)e.state_query("kb_par_shared", {"s/1", "l/1"}, {"g/1"});
    } catch (const Error& err) {
      if (err.kind() == ErrorKind::usage) refused[w] = err.what();
    }
    made_local[w] = e.state_query("kb_par_shared", {"l/1"}, {"h/1"}).evaluate({}).empty();
  });
  for (std::size_t w = 0; w < 2; ++w) {
    CHECK_THAT(refused[w], Contains("fluents s/1 are shared by every thread") &&
                               Contains("declare_thread_local"));
    CHECK(made_local[w]);
  }
  // alone, shared fluents are fine
  bool alone = false;
  e.parallel(1, [&](std::size_t) {
    alone = e.state_query("kb_par_shared", {"s/1"}, {"g/1"}).evaluate({}).empty();
  });
  CHECK(alone);
}

TEST_CASE("the nesting limit holds in workers", "[parallel][nesting]") {
  Engine& e = watched_engine();
  e.consult("kb_par_nest", "ok.\n", "nest.pl");
  const auto nested = [](int depth) {
    std::string t = "X = ";
    for (int i = 0; i < depth; ++i) t += "f(";
    t += "a";
    for (int i = 0; i < depth; ++i) t += ")";
    return t;
  };
  std::vector<std::size_t> rows(2, 0);
  std::vector<ErrorKind> deep(2, ErrorKind::usage);
  e.parallel(2, [&](std::size_t w) {
    rows[w] = e.query_all("kb_par_nest", nested(999)).size();
    try {
      (void)e.query_all("kb_par_nest", nested(20000));
    } catch (const QueryError& err) {
      deep[w] = err.kind();
    }
  });
  for (std::size_t w = 0; w < 2; ++w) {
    CHECK(rows[w] == 1);
    CHECK(deep[w] == ErrorKind::syntax);
  }
}
