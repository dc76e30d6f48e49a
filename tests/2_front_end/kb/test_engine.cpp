// Tests for the rmdp::kb embedded SWI-Prolog engine (Catch2 2.13).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"
#include "support/test_support.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;
using rmdp::test::expect_throw;

namespace {

Engine& engine() {
  return Engine::instance();
}

bool has_diag(const Error& e, int line, const std::string& fragment) {
  for (const auto& d : e.diagnostics())
    if (d.where.line == line && d.message.find(fragment) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("engine starts once and answers simple queries", "[engine]") {
  Engine& e = engine();
  CHECK(&e == &Engine::instance());
  CHECK_THROWS_AS(Engine::initialise(EngineOptions{}), std::logic_error);

  e.consult("kb_basic", R"PL(
parent(tom, bob).
parent(bob, ann).
parent(bob, pat).
grandparent(X, Z) :- parent(X, Y), parent(Y, Z).
size(ann, 3). size(pat, 2.5). label(ann, "Ann").
)PL",
            "basic.pl");
  Solutions s = e.query_all("kb_basic", "grandparent(tom, G)");
  REQUIRE(s.size() == 2);
  REQUIRE(s.variables == std::vector<std::string>{"G"});
  CHECK(s.at(0, "G") == Value::atom("ann"));
  CHECK(s.at(1, "G") == Value::atom("pat"));
  CHECK(e.succeeds("kb_basic", "parent(tom, bob)"));
  CHECK_FALSE(e.succeeds("kb_basic", "parent(bob, tom)"));

  // conversions: ints, floats, strings, lists, compounds
  s = e.query_all(
      "kb_basic",
      "size(ann, N), size(pat, F), label(ann, S), L = [1, a, f(x, \"y\")], _Hidden = 1");
  REQUIRE(s.size() == 1);
  REQUIRE(s.variables == std::vector<std::string>{"N", "F", "S", "L"});
  CHECK(s.at(0, "N").as_integer() == 3);
  CHECK(s.at(0, "F").as_floating() == 2.5);
  CHECK(s.at(0, "S") == Value::string("Ann"));
  CHECK(s.at(0, "L").to_string() == R"([1, a, f(x, "y")])");

  // library predicates the sandbox allows
  s = e.query_all("kb_basic",
                  "findall(X, parent(bob, X), Xs), length(Xs, N), msort(Xs, Ys), last(Ys, Z)");
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "N").as_integer() == 2);
  CHECK(s.at(0, "Z") == Value::atom("pat"));

  // max_solutions
  QueryOptions one;
  one.max_solutions = 1;
  CHECK(e.query_all("kb_basic", "parent(_, X)", one).size() == 1);
}

TEST_CASE("prepared queries with parameters", "[engine]") {
  Engine& e = engine();
  e.consult("kb_prep",
            "edge(a,b). edge(b,c). edge(c,d).\npath(X,Y) :- edge(X,Y).\npath(X,Y) :- edge(X,Z), "
            "path(Z,Y).\n",
            "prep.pl");
  PreparedQuery q = e.prepare("kb_prep", "path(From, To)", {"From"});
  CHECK(q.variables() == std::vector<std::string>{"To"});
  const Value from_a[] = {Value::atom("a")};
  CHECK(q.all(from_a).size() == 3);
  const Value from_c[] = {Value::atom("c")};
  Solutions s = q.all(from_c);
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "To") == Value::atom("d"));
  CHECK_THROWS_AS(q.all(), std::invalid_argument);
  CHECK_THROWS_AS(e.prepare("kb_prep", "path(X, Y)", {"Nope"}), QueryError);
}

TEST_CASE("consult reports lines of the enclosing file (line offset)", "[consult][lines]") {
  Engine& e = engine();
  // A Prolog block that starts at line 40 of domain.rmdp
  const char* block =
      "cell(c1).\n"                     // line 40
      "cell(c2).\n"                     // line 41
      "half(X, Y) :- Y is X / 2.\n"     // line 42
      "bad(X) :- Y is X + 1, Y > 0.\n"  // line 43
      "worse(X) :- bad(X).\n";          // line 44
  e.consult("kb_lines", block, "domain.rmdp", 40);
  CHECK(e.query_all("kb_lines", "cell(X)").size() == 2);

  // runtime error inside bad/1 is reported at domain.rmdp:43
  auto err = expect_throw<QueryError>([&] { (void)e.query_all("kb_lines", "worse(abc)"); });
  INFO(err.what());
  CHECK(err.kind() == ErrorKind::runtime);
  CHECK(err.where().file == "domain.rmdp");
  CHECK(err.where().line == 43);
  CHECK_THAT(err.what(), Contains("domain.rmdp:43") && Contains("bad/1") && Contains("abc"));

  // type error from a builtin called by half/2 (line 42)
  err = expect_throw<QueryError>([&] { (void)e.query_all("kb_lines", "half(abc, Y)"); });
  CHECK(err.where().line == 42);
  CHECK_THAT(err.what(), Contains("half/2"));

  // clauses are compiled with arithmetic optimisation: unknown functions
  // are reported at consult time, at the clause's line
  auto cerr = expect_throw<ConsultError>(
      [&] { e.consult("kb_arith", "ok.\np(X) :- X is foo + 1.\n", "a.rmdp", 20); });
  INFO(cerr.what());
  CHECK(has_diag(cerr, 21, "clause for p/1"));
  CHECK_THAT(cerr.what(), Contains("a.rmdp:21") && Contains("foo"));

  // several blocks of one file consulted together keep their own offsets
  const Source blocks[] = {
      {"room(r1).\nroom(r2).\n", "house.rmdp", 10},
      {"big(R) :- room(R), R \\== r1.\n", "house.rmdp", 30},
  };
  e.consult("kb_blocks", blocks);
  CHECK(e.query_all("kb_blocks", "big(R)").size() == 1);
  const Source bad_blocks[] = {
      {"room(r1).\n", "house.rmdp", 10},
      {"\nbig(R) :- room(R)\nsmall(r).\n", "house.rmdp", 30},
  };
  auto serr = expect_throw<ConsultError>([&] { e.consult("kb_blocks2", bad_blocks); });
  REQUIRE(serr.diagnostics().size() == 1);
  CHECK(serr.diagnostics()[0].where.line == 31);
  // unknown modules are usage errors
  auto uerr = expect_throw<QueryError>([&] { (void)e.query_all("kb_never_consulted", "true"); });
  CHECK(uerr.kind() == ErrorKind::usage);
}

TEST_CASE("syntax errors are reported with lines of the enclosing file", "[consult][syntax]") {
  Engine& e = engine();
  const char* text =
      "ok(1).\n"                         // 100
      "missing_period(a)\n"              // 101
      "next(b).\n"                       // 102
      "unbalanced(X) :- (a(X), b(X).\n"  // 103
      "fine(2).\n"                       // 104
      "arg_error(X) :- foo(,X).\n";      // 105
  auto err = expect_throw<ConsultError>([&] { e.consult("kb_syntax", text, "dom.rmdp", 100); });
  INFO(err.what());
  CHECK(err.kind() == ErrorKind::syntax);
  REQUIRE(err.diagnostics().size() == 3);
  // SWI reports the position where the reader noticed the problem: the end
  // of the line that lacks the period, and the '.' that closes too early.
  CHECK(err.diagnostics()[0].where.line == 101);
  CHECK(err.diagnostics()[1].where.line == 103);
  CHECK(err.diagnostics()[2].where.line == 105);
  for (const auto& d : err.diagnostics()) {
    CHECK(d.where.file == "dom.rmdp");
    CHECK(d.kind == ErrorKind::syntax);
    CHECK(d.where.column > 0);
  }
  CHECK_THAT(err.what(), Contains("dom.rmdp:101:") && Contains("Operator expected"));
  // all-or-nothing: nothing of the failed consult is visible
  CHECK_THROWS_AS(e.query_all("kb_syntax", "ok(X)"), QueryError);

  // missing period at end of text, and unterminated quoted atom
  err = expect_throw<ConsultError>([&] { e.consult("kb_syntax", "a(1).\nb(2)", "eof.pl", 7); });
  REQUIRE(err.diagnostics().size() == 1);
  CHECK(err.diagnostics()[0].where.line == 8);
  CHECK_THAT(err.what(), Contains("end of file"));
  err = expect_throw<ConsultError>(
      [&] { e.consult("kb_syntax", "a(1).\nb('oops).\nc(3).\n", "q.pl", 1); });
  CHECK(err.diagnostics().at(0).where.line == 2);
}

TEST_CASE("sandbox rejects unsafe clauses and directives, naming file:line and predicate",
          "[sandbox]") {
  Engine& e = engine();
  const char* text =
      "safe(X) :- member(X, [1,2,3]).\n"            // 1
      "danger :- shell('rm -rf /').\n"              // 2
      "peek(S) :- open('/etc/passwd', read, S).\n"  // 3
      "load :- consult('/tmp/evil.pl').\n"          // 4
      "sys :- assertz(system:hacked).\n"            // 5
      "meta(G) :- call(G).\n"                       // 6
      "nap :- sleep(100).\n"                        // 7
      "grow :- assertz(fact(1)).\n"                 // 8
      "undefined_call :- no_such_pred(1).\n"        // 9
      ":- shell(ls).\n"                             // 10
      ":- initialization(halt).\n"                  // 11
      ":- module(m, []).\n"                         // 12
      "naps(L) :- maplist(sleep, L).\n";            // 13
  auto err = expect_throw<ConsultError>([&] { e.consult("kb_evil", text, "evil.pl", 1); });
  INFO(err.what());
  CHECK(err.kind() == ErrorKind::sandbox);
  CHECK(has_diag(err, 2, "clause for danger/0: calls shell/1"));
  CHECK(has_diag(err, 3, "clause for peek/1: calls open/3"));
  CHECK(has_diag(err, 4, "clause for load/0: calls consult/1"));
  CHECK(has_diag(err, 5, "clause for sys/0: calls assertz(system:hacked)"));
  CHECK(has_diag(err, 6, "only known at run time"));
  CHECK(has_diag(err, 7, "sleep/1"));
  CHECK(has_diag(err, 8, "assertz/1"));
  CHECK(has_diag(err, 9, "undefined predicate no_such_pred/1"));
  CHECK(has_diag(err, 10, "directive: calls shell/1"));
  CHECK(has_diag(err, 11, "halt"));
  CHECK(has_diag(err, 12, "not allowed"));
  CHECK(has_diag(err, 13, "sleep/1"));
  CHECK_FALSE(has_diag(err, 1, ""));
  CHECK_THAT(err.what(), Contains("evil.pl:2: error: clause for danger/0: calls shell/1"));
  // nothing was loaded, not even the safe clause
  CHECK_THROWS_AS(e.query_all("kb_evil", "safe(X)"), QueryError);

  // queries are checked too
  e.consult("kb_evil", "safe(X) :- member(X, [1,2,3]).\n", "evil.pl", 1);
  CHECK(e.query_all("kb_evil", "safe(X)").size() == 3);
  auto qerr = expect_throw<QueryError>([&] { (void)e.query_all("kb_evil", "shell(ls)"); });
  CHECK(qerr.kind() == ErrorKind::sandbox);
  CHECK_THAT(qerr.what(), Contains("shell/1"));
  CHECK_THROWS_AS(e.query_all("kb_evil", "open(f, write, S)"), QueryError);
  CHECK_THROWS_AS(e.query_all("kb_evil", "consult(f)"), QueryError);
  CHECK_THROWS_AS(e.query_all("kb_evil", "G = shell(ls), call(G)"), QueryError);

  // system/library modules are not knowledge bases
  CHECK_THROWS_AS(e.consult("user", "x.", "u.pl"), ConsultError);
  CHECK_THROWS_AS(e.consult("lists", "x.", "u.pl"), ConsultError);
  // redefining a builtin is a load error at the right line
  err = expect_throw<ConsultError>([&] { e.consult("kb_builtin", "ok.\natom(x).\n", "b.pl", 1); });
  CHECK(has_diag(err, 2, "atom/1"));
}

TEST_CASE("allowed directives: dynamic, op, use_module(library), safe goals",
          "[consult][directives]") {
  Engine& e = engine();
  auto warnings = e.consult("kb_dir", R"PL(:- dynamic at/1.
:- op(700, xfx, ===>).
:- use_module(library(lists)).
a ===> b.
reach(X, Y) :- X ===> Y.
here(C) :- at(C).
:- assertz(at(start)).
single(X, Y) :- at(X).
)PL",
                            "dir.pl", 1);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].severity == Diagnostic::Severity::warning);
  CHECK(warnings[0].where.line == 8);
  CHECK_THAT(warnings[0].message, Contains("Y"));
  CHECK(e.succeeds("kb_dir", "reach(a, b)"));
  CHECK(e.succeeds("kb_dir", "here(start)"));
  // the operator is local to the module
  CHECK_THROWS_AS(e.query_all("kb_basic", "X = (a ===> b)"), QueryError);
  // static predicates cannot be extended by a later consult
  auto err =
      expect_throw<ConsultError>([&] { e.consult("kb_dir", "reach(c, d).\n", "dir2.pl", 5); });
  CHECK(has_diag(err, 5, "already defined at dir.pl:5"));
  // ... but dynamic ones can
  e.consult("kb_dir", "at(other).\n", "dir2.pl", 1);
  CHECK(e.query_all("kb_dir", "here(X)").size() == 2);
  // goal directives run under the time limit; a failing or looping one
  // rejects the whole consult
  QueryOptions quick;
  quick.time_limit = 200ms;
  err = expect_throw<ConsultError>([&] {
    e.consult("kb_dir_loop", "x(1).\n:- x(2).\n:- between(1, inf, _), fail.\n", "d.pl", 1, quick);
  });
  INFO(err.what());
  CHECK(has_diag(err, 2, "directive failed"));
  CHECK(has_diag(err, 3, "time limit of 0.2 s exceeded"));
  CHECK_THROWS_AS(e.succeeds("kb_dir_loop", "x(1)"), QueryError);  // rolled back

  // unload and reload
  e.unload("kb_dir");
  CHECK_THROWS_AS(e.query_all("kb_dir", "here(X)"), QueryError);
  e.consult("kb_dir", "reach(c, d).\n", "dir3.pl", 1);
  CHECK(e.succeeds("kb_dir", "reach(c, d)"));
}

TEST_CASE("time limit stops looping rules and the engine stays usable", "[limits][time]") {
  Engine& e = engine();
  e.consult("kb_loop",
            "p :- p.\n"                            // 1
            "loop(X) :- loop(s(X)).\n"             // 2
            "spin :- between(1, inf, _), fail.\n"  // 3
            "ok(yes).\n",
            "loop.pl", 1);
  QueryOptions lim;
  lim.time_limit = 300ms;
  // The time limit ends a query on one of two documented paths: the time-limit exception, which
  // names the goal and the innermost user predicate with its file and line; or, when the goal has
  // not handled the exception a grace period after the deadline (which a busy machine can cause by
  // not scheduling the Prolog thread), the abort, whose message says the goal intercepted it.
  // Both must name the limit and the goal and leave the engine usable. The first path is retried
  // until it occurs, so that its location is checked for every goal; a goal that only ever takes
  // the second path fails.
  const auto limited = [&](const char* goal) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      INFO("goal " << goal << ", attempt " << attempt);
      const auto t0 = std::chrono::steady_clock::now();
      auto err = expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_loop", goal, lim); });
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      INFO(err.what());
      CHECK(err.kind() == ErrorKind::time_limit);
      CHECK_THAT(err.what(), Contains("time limit of 0.3 s exceeded") && Contains(goal));
      CHECK(secs < 2.0);
      CHECK(e.succeeds("kb_loop", "ok(yes)"));  // usable afterwards
      if (std::string(err.what()).find("intercepted the time-limit exception and was aborted") ==
          std::string::npos)
        return err;
    }
    FAIL("the time limit of `" << goal << "` took the abort path five times in a row");
    throw std::logic_error("unreachable");
  };
  for (const char* goal : {"p", "loop(a)", "spin"}) {
    const LimitExceeded err = limited(goal);
    INFO(err.what());
    CHECK(err.where().file == "loop.pl");
  }
  auto err = limited("p");
  CHECK_THAT(err.what(), Contains("p/0") && Contains("loop.pl:1"));
  err = limited("loop(a)");
  CHECK_THAT(err.what(), Contains("loop/1") && Contains("loop.pl:2"));

  // a rule that catches everything cannot catch the time limit
  e.consult("kb_sneaky", "p :- p.\nsneaky :- catch(p, _, true), sneaky.\nok.\n", "sneaky.pl", 1);
  const auto t0 = std::chrono::steady_clock::now();
  err = expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_sneaky", "sneaky", lim); });
  INFO(err.what());
  CHECK(std::chrono::steady_clock::now() - t0 < 2s);
  CHECK(err.kind() == ErrorKind::time_limit);
  CHECK_THAT(err.what(), Contains("time limit of 0.3 s exceeded"));
  CHECK(e.succeeds("kb_sneaky", "ok"));

  // the engine default (5 s) applies when no limit is given: just check a fast query
  CHECK(e.query_all("kb_loop", "ok(X)").size() == 1);
}

TEST_CASE("stack limit stops exploding rules and the engine stays usable", "[limits][stack]") {
  Engine& e = engine();
  e.consult("kb_explode",
            "grow(L) :- grow([x|L]).\n"                  // 1
            "deep(N) :- N1 is N + 1, deep(N1), true.\n"  // 2
            "huge(L) :- numlist(1, 500000000, L).\n"     // 3
            "ok(yes).\n",
            "explode.pl", 1);
  QueryOptions lim;
  lim.time_limit = 20s;
  lim.stack_limit_bytes = std::size_t{64} << 20;
  for (const char* goal : {"grow([])", "deep(0)", "huge(L)"}) {
    auto err = expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_explode", goal, lim); });
    INFO(err.what());
    CHECK(err.kind() == ErrorKind::stack_limit);
    CHECK_THAT(err.what(), Contains("stack limit of 64.0 MB exceeded") && Contains(goal));
    CHECK(e.succeeds("kb_explode", "ok(yes)"));
  }
  auto err = expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_explode", "grow([])", lim); });
  CHECK_THAT(err.what(), Contains("grow/1") && Contains("explode.pl:1"));
  err = expect_throw<LimitExceeded>([&] { (void)e.query_all("kb_explode", "deep(0)", lim); });
  CHECK_THAT(err.what(), Contains("deep/1") && Contains("explode.pl:2"));
  // after the per-query limit, the default stack limit is back: this needs > 64 MB (a generous
  // time limit: on a loaded machine, or under sanitizers, building the list can take seconds)
  QueryOptions slow;
  slow.time_limit = 120s;
  Solutions s = e.query_all("kb_explode", "numlist(1, 3000000, L), length(L, N)", slow);
  CHECK(s.at(0, "N").as_integer() == 3000000);
}

TEST_CASE("engine rejects calls from another thread", "[engine][threads]") {
  Engine& e = engine();
  bool threw = false;
  std::thread t([&] {
    try {
      (void)e.succeeds("kb_basic", "true");
    } catch (const std::logic_error&) {
      threw = true;
    }
  });
  t.join();
  CHECK(threw);
}

namespace {
// A small grid-world domain: 10x10 cells in 4 rooms, doors, a key.
std::string grid_domain() {
  std::string kb =
      ":- dynamic at/1.\n"
      ":- dynamic holding/1.\n"
      "in_room(R) :- at(C), cell_room(C, R).\n"
      "see_door(D) :- in_room(R), door(D, R, _).\n"
      "near_key(K) :- at(C), key_at(K, C2), adjacent(C, C2).\n"
      "allowed(move(C2)) :- at(C), adjacent(C, C2), \\+ wall(C2).\n"
      "allowed(open(D)) :- see_door(D), locked(D), holding(K), opens(K, D).\n"
      "allowed(pick(K)) :- near_key(K), \\+ holding(K).\n"
      "adjacent(c(X,Y), c(X1,Y)) :- cell(X,Y), X1 is X+1, cell(X1,Y).\n"
      "adjacent(c(X,Y), c(X1,Y)) :- cell(X,Y), X1 is X-1, cell(X1,Y).\n"
      "adjacent(c(X,Y), c(X,Y1)) :- cell(X,Y), Y1 is Y+1, cell(X,Y1).\n"
      "adjacent(c(X,Y), c(X,Y1)) :- cell(X,Y), Y1 is Y-1, cell(X,Y1).\n"
      "cell(X, Y) :- between(0, 9, X), between(0, 9, Y).\n"
      "cell_room(c(X,Y), R) :- ( X < 5 -> ( Y < 5 -> R = r1 ; R = r2 ) ; ( Y < 5 -> R = r3 ; R = "
      "r4 ) ).\n"
      "wall(c(5,5)).\n"
      "door(d1, r1, r2). door(d2, r1, r3). door(d3, r2, r4). door(d4, r3, r4).\n"
      "locked(d2). locked(d4).\n"
      "key_at(k1, c(2,2)).\n"
      "opens(k1, d2).\n";
  return kb;
}
// Flat version for the fast path: cells are atoms c_X_Y.
std::string flat_domain() {
  std::string kb =
      ":- dynamic at/1.\n"
      ":- dynamic holding/1.\n"
      "in_room(R) :- at(C), cell_room(C, R).\n"
      "see_door(D) :- in_room(R), door(D, R, _).\n"
      "near_key(K) :- at(C), key_at(K, C2), adj(C, C2).\n"
      "can_move(C2) :- at(C), adj(C, C2), \\+ wall(C2).\n"
      "can_open(D) :- see_door(D), locked(D), holding(K), opens(K, D).\n"
      "can_pick(K) :- near_key(K), \\+ holding(K).\n"
      "wall(c_5_5).\n"
      "door(d1, r1, r2). door(d2, r1, r3). door(d3, r2, r4). door(d4, r3, r4).\n"
      "locked(d2). locked(d4).\n"
      "key_at(k1, c_2_2).\n"
      "opens(k1, d2).\n";
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) {
      const std::string c = "c_" + std::to_string(x) + "_" + std::to_string(y);
      const char* room = x < 5 ? (y < 5 ? "r1" : "r2") : (y < 5 ? "r3" : "r4");
      kb += "cell_room(" + c + ", " + room + ").\n";
      const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx >= 0 && nx < 10 && ny >= 0 && ny < 10)
          kb += "adj(" + c + ", c_" + std::to_string(nx) + "_" + std::to_string(ny) + ").\n";
      }
    }
  return kb;
}
}  // namespace

TEST_CASE("state queries: assert fluents, derive atoms, retract", "[state]") {
  Engine& e = engine();
  e.consult("kb_flat", flat_domain(), "flat.rmdp", 1);
  StateQuery sq =
      e.state_query("kb_flat", {"at/1", "holding/1"},
                    {"in_room/1", "see_door/1", "can_move/1", "can_open/1", "can_pick/1"});
  const Symbol at = e.symbol("at"), holding = e.symbol("holding");
  std::vector<GroundAtom> state{{at, {e.symbol("c_2_1")}}, {holding, {e.symbol("k1")}}};
  std::vector<GroundAtom> derived = sq.evaluate(state);
  std::vector<std::string> text;
  for (const auto& g : derived) text.push_back(e.to_string(g));
  INFO([&] {
    std::string s;
    for (auto& t : text) s += t + " ";
    return s;
  }());
  CHECK(text == std::vector<std::string>{"can_move(c_1_1)", "can_move(c_2_0)", "can_move(c_2_2)",
                                         "can_move(c_3_1)", "can_open(d2)", "in_room(r1)",
                                         "see_door(d1)", "see_door(d2)"});
  // fluents were retracted
  CHECK_FALSE(e.succeeds("kb_flat", "at(_)"));
  CHECK_FALSE(e.succeeds("kb_flat", "holding(_)"));
  // not holding the key: can pick it instead of opening
  state.pop_back();
  derived = sq.evaluate(state);
  CHECK(std::find(derived.begin(), derived.end(),
                  GroundAtom{e.symbol("can_pick"), {e.symbol("k1")}}) != derived.end());
  // non-fluent facts are rejected before touching Prolog
  std::vector<GroundAtom> bad{{e.symbol("wall"), {e.symbol("c_0_0")}}};
  CHECK_THROWS_AS(sq.evaluate(bad), std::invalid_argument);
  // integer arguments work
  e.consult("kb_ints", ":- dynamic pos/2.\nnext(X1, Y) :- pos(X, Y), X1 is X + 1.\n", "ints.pl");
  StateQuery iq = e.state_query("kb_ints", {"pos/2"}, {"next/2"});
  std::vector<GroundAtom> st{{e.symbol("pos"), {Constant::integer(3), Constant::integer(-4)}}};
  auto r = iq.evaluate(st);
  REQUIRE(r.size() == 1);
  CHECK(e.to_string(r[0]) == "next(4, -4)");
  CHECK_THROWS_AS(e.state_query("kb_ints", {"next/2"}, {"next/2"}), QueryError);  // not dynamic
}

TEST_CASE("benchmark: 10^4 assert/query/retract cycles", "[bench]") {
  Engine& e = engine();
  const std::string flat = flat_domain() +
                           ":- dynamic visited/1.\n"
                           "frontier(C2) :- visited(C), adj(C, C2), \\+ visited(C2).\n";
  const auto c0 = std::chrono::steady_clock::now();
  e.consult("kb_bench_flat", flat, "flat.rmdp", 1);
  const double consult_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
  e.consult("kb_bench_grid", grid_domain(), "grid.rmdp", 1);
  constexpr int N = 10000;
  // Wall and process-CPU time per cycle (the machine may be shared: CPU time
  // is the more stable number; it includes the watchdog thread, ~0).
  struct Timer {
    std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
    std::clock_t cpu = std::clock();
    [[nodiscard]] std::pair<double, double> per(int n) const {
      const double w =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall)
              .count();
      const double c = 1e6 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
      return {w / n, c / n};
    }
  };

  // 1. Fast path: StateQuery over symbols, one Prolog call per state.
  std::vector<Symbol> cells;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      cells.push_back(e.symbol("c_" + std::to_string(x) + "_" + std::to_string(y)));
  const Symbol at = e.symbol("at"), holding = e.symbol("holding"), k1 = e.symbol("k1");
  StateQuery sq =
      e.state_query("kb_bench_flat", {"at/1", "holding/1"},
                    {"in_room/1", "see_door/1", "can_move/1", "can_open/1", "can_pick/1"});
  std::vector<GroundAtom> state(2), out;
  std::size_t total = 0;
  Timer t0;
  for (int i = 0; i < N; ++i) {
    state[0] = GroundAtom{at, {cells[static_cast<std::size_t>(i % 100)]}};
    state[1] = GroundAtom{holding, {k1}};
    sq.evaluate(std::span<const GroundAtom>(state.data(), (i % 2) ? 2 : 1), out);
    total += out.size();
  }
  const auto fast_us = t0.per(N);

  // 2. Same, without the time limit (measures call_with_time_limit overhead).
  QueryOptions nolimit;
  nolimit.time_limit = 0ms;
  t0 = Timer{};
  for (int i = 0; i < N; ++i) {
    state[0] = GroundAtom{at, {cells[static_cast<std::size_t>(i % 100)]}};
    sq.evaluate(std::span<const GroundAtom>(state.data(), (i % 2) ? 2 : 1), out, nolimit);
  }
  const auto nolimit_us = t0.per(N);

  // 2b. Fixed cost of one round trip: assert one fluent, derive nothing, retract.
  StateQuery empty = e.state_query("kb_bench_flat", {"at/1"}, {});
  t0 = Timer{};
  for (int i = 0; i < N; ++i) {
    state[0] = GroundAtom{at, {cells[static_cast<std::size_t>(i % 100)]}};
    empty.evaluate(std::span<const GroundAtom>(state.data(), 1), out);
  }
  const auto roundtrip_us = t0.per(N);

  // 2c. Bigger states: at/1 + 20 visited/1 fluents, 6 derived predicates.
  const Symbol visited = e.symbol("visited");
  StateQuery big = e.state_query(
      "kb_bench_flat", {"at/1", "holding/1", "visited/1"},
      {"in_room/1", "see_door/1", "can_move/1", "can_open/1", "can_pick/1", "frontier/1"});
  std::vector<GroundAtom> bstate;
  std::size_t btotal = 0;
  t0 = Timer{};
  for (int i = 0; i < N; ++i) {
    bstate.clear();
    bstate.push_back(GroundAtom{at, {cells[static_cast<std::size_t>(i % 100)]}});
    for (int k = 0; k < 20; ++k)
      bstate.push_back(GroundAtom{visited, {cells[static_cast<std::size_t>((i + 7 * k) % 100)]}});
    big.evaluate(bstate, out);
    btotal += out.size();
  }
  const auto big_us = t0.per(N);

  // 4. Text path: three text queries per state (parse + sandbox fast path each time).
  t0 = Timer{};
  for (int i = 0; i < N / 10; ++i) (void)e.query_all("kb_bench_flat", "cell_room(c_1_2, R)");
  const auto text_us = t0.per(N / 10);

  // 5. Prepared query with a parameter (no assert): can_move from a given cell.
  e.consult("kb_bench_p", flat_domain() + "moves(C, C2) :- adj(C, C2), \\+ wall(C2).\n", "p.rmdp",
            1);
  PreparedQuery pq = e.prepare("kb_bench_p", "moves(C, C2)", {"C"});
  t0 = Timer{};
  std::size_t prows = 0;
  for (int i = 0; i < N; ++i) {
    const Value arg[] = {
        Value::atom("c_" + std::to_string((i % 100) / 10) + "_" + std::to_string(i % 10))};
    prows += pq.all(arg).size();
  }
  const auto prepared_us = t0.per(N);

  std::printf(
      "\n[bench] StateQuery (assert 1-2 fluents, derive 5 predicates, retract), %d cycles:\n", N);
  std::printf(
      "[bench]   with 5 s time limit : wall %6.2f us, cpu %6.2f us per cycle (%.1f derived "
      "atoms/cycle)\n",
      fast_us.first, fast_us.second, static_cast<double>(total) / N);
  std::printf("[bench]   without time limit  : wall %6.2f us, cpu %6.2f us per cycle\n",
              nolimit_us.first, nolimit_us.second);
  std::printf(
      "[bench]   round trip only (1 fluent, no derived predicates): wall %6.2f us, cpu %6.2f us\n",
      roundtrip_us.first, roundtrip_us.second);
  std::printf(
      "[bench] StateQuery, 21 fluents + 6 derived predicates: wall %6.2f us, cpu %6.2f us per "
      "cycle "
      "(%.1f derived atoms/cycle)\n",
      big_us.first, big_us.second, static_cast<double>(btotal) / N);
  std::printf(
      "[bench] consult of the %zu-byte flat domain (~%zu clauses, sandbox-checked): %.1f ms\n",
      flat.size(), static_cast<std::size_t>(std::count(flat.begin(), flat.end(), '\n')),
      consult_ms);
  std::printf(
      "[bench] Text query_all(\"cell_room(c_1_2, R)\"): wall %6.2f us, cpu %6.2f us "
      "(parse+check+run)\n",
      text_us.first, text_us.second);
  std::printf(
      "[bench] PreparedQuery moves(C, C2) with C bound: wall %6.2f us, cpu %6.2f us (%.1f rows)\n",
      prepared_us.first, prepared_us.second, static_cast<double>(prows) / N);
  CHECK(total > 0);
  CHECK(fast_us.second < 1000.0);  // generous sanity bound

  // 6. Domain with structured cells c(X,Y): fluents cannot be passed as
  // GroundAtom (flat only), so use a prepared query with the cell as a
  // parameter; allowed/1 derives compound actions such as move(c(1,2)).
  PreparedQuery allowed = e.prepare("kb_bench_grid", "adjacent(C, C2), \\+ wall(C2)", {"C"});
  t0 = Timer{};
  std::size_t grows = 0;
  for (int i = 0; i < N / 10; ++i) {
    const Value cell[] = {
        Value::compound("c", {Value::integer(i % 10), Value::integer((i / 10) % 10)})};
    grows += allowed.all(cell).size();
  }
  const auto grid_us = t0.per(N / 10);
  std::printf(
      "[bench] PreparedQuery over c(X,Y) cells (arithmetic adjacency): wall %6.2f us, cpu %6.2f us "
      "(%.1f rows)\n",
      grid_us.first, grid_us.second, static_cast<double>(grows) / (N / 10));
  CHECK(grows > 0);
}
