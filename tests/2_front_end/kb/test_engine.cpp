// Tests for the rmdp::kb embedded SWI-Prolog engine (Catch2 2.13).
#include <catch2/catch.hpp>

#include <chrono>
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
