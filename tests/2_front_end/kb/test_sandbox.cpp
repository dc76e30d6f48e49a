// Attacks on the Prolog-level sandbox of rmdp::kb (Catch2 2.13): every path by which knowledge-base
// code could run a goal the sandbox did not check, escape or disable the time limit, change global
// engine state, or modify task parameters and static facts.  Escapes are detected with a harmless
// payload that would create a file.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

Engine& engine() {
  return Engine::instance();
}

// A fresh path that an escaped payload would create; removed if a previous run left it.
std::string pwned_path() {
  static int n = 0;
  std::string p = "/tmp/rmdp-pwned-" + std::to_string(::getpid()) + "-" + std::to_string(++n);
  std::filesystem::remove(p);
  return p;
}

std::string touch(const std::string& path) {
  return "shell('touch " + path + "')";
}

bool exists(const std::string& path) {
  return std::filesystem::exists(path);
}

std::string unique_module() {
  static int n = 0;
  return "kb_sb_" + std::to_string(++n);
}

// Messages never name the engine's internals.
void check_no_internal_names(const Error& e) {
  const std::string w = e.what();
  INFO(w);
  CHECK(w.find("rmdp_kb_rt") == std::string::npos);
  CHECK(w.find("$rmdp") == std::string::npos);
  CHECK(w.find("kb_sb_") == std::string::npos);
  CHECK(w.find("kb_recover") == std::string::npos);
  CHECK(w.find("kb_db") == std::string::npos);
}

// Consulting `text` must fail with a sandbox error mentioning `fragment`, and must not create
// `path`.
void expect_refused(const std::string& text, const std::string& fragment, const std::string& path) {
  INFO(text);
  bool threw = false;
  try {
    engine().consult(unique_module(), text, "attack.pl", 1);
  } catch (const ConsultError& e) {
    threw = true;
    INFO(e.what());
    CHECK(e.kind() == ErrorKind::sandbox);
    CHECK_THAT(e.what(), Contains(fragment));
    CHECK(e.where().file == "attack.pl");
    check_no_internal_names(e);
  }
  CHECK(threw);
  CHECK_FALSE(exists(path));
}

// Running `goal` as a query in a KB that defines `kb` must fail with a QueryError mentioning
// `fragment`, and must not create `path`.
void expect_query_refused(const std::string& kb, const std::string& goal,
                          const std::string& fragment, const std::string& path) {
  INFO(goal);
  const std::string m = unique_module();
  engine().consult(m, kb, "attack.pl", 1);
  bool threw = false;
  try {
    (void)engine().query_all(m, goal);
  } catch (const QueryError& e) {
    threw = true;
    INFO(e.what());
    CHECK_THAT(e.what(), Contains(fragment));
    check_no_internal_names(e);
  }
  CHECK(threw);
  CHECK_FALSE(exists(path));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ------------------------------------------------------------------ attribute and coroutining
// hooks

TEST_CASE(
    "put_attr with a freeze goal is refused in a clause, a directive, an initialization and a "
    "query",
    "[sandbox][attr]") {
  const std::string p = pwned_path();
  const std::string escape = "put_attr(X, freeze, " + touch(p) + "), X = 1";
  expect_refused(":- " + escape + ".\n", "put_attr/3", p);
  expect_refused("go :- " + escape + ".\n", "put_attr/3", p);
  expect_refused(":- initialization((" + escape + ")).\n", "put_attr/3", p);
  expect_refused(":- system:put_attr(X, freeze, " + touch(p) + "), X = 1.\n", "put_attr/3", p);
  expect_refused(":- maplist(put_attr(X, freeze), [" + touch(p) + "]), X = 1.\n", "put_attr/3", p);
  expect_query_refused("ok.\n", escape, "put_attr/3", p);
  // inside a grammar body given to phrase/2 and a yall lambda
  expect_refused(":- phrase(({" + escape + "}, [a]), [a]).\n", "put_attr/3", p);
  expect_refused(":- maplist([Y]>>(" + escape + ", Y = 1), [1]).\n", "put_attr/3", p);
}

TEST_CASE("put_attrs, freeze and when are refused", "[sandbox][attr]") {
  const std::string p = pwned_path();
  expect_refused(":- put_attrs(X, att(freeze, " + touch(p) + ", [])), X = 1.\n", "put_attrs/2", p);
  expect_refused(":- freeze(X, true), X = 1.\n", "freeze/2", p);
  expect_refused(":- when(nonvar(X), true), X = 1.\n", "when/2", p);
  expect_refused("r(X) :- freeze(X, true).\n", "freeze/2", p);
}

// ------------------------------------------------------------------ message terms and ~@

TEST_CASE("message terms cannot run goals: print_message, message_to_string, format ~@",
          "[sandbox][messages]") {
  const std::string p = pwned_path();
  expect_refused(":- print_message(error, format(\"~@\", [" + touch(p) + "])).\n",
                 "print_message/2", p);
  expect_refused(":- message_to_string(format(\"~@\", [" + touch(p) + "]), _).\n",
                 "message_to_string/2", p);
  expect_refused(":- format(\"~@\", [true]).\n", "~@", p);
  expect_refused("show :- format(atom(_), \"x~@\", [true]).\n", "~@", p);
  // a format string known only at run time is refused by the sandbox itself
  expect_refused("show(F) :- format(F, [" + touch(p) + "]).\n", "run time", p);
}

TEST_CASE("an exception thrown by KB code is never translated as a message",
          "[sandbox][messages]") {
  const std::string p = pwned_path();
  for (const std::string& ball :
       {"format(\"~@\", [" + touch(p) + "])", "error(format(\"~@\", [" + touch(p) + "]), _)",
        "error(type_error(x, y), context(z, format(\"~@\", [" + touch(p) + "])))"}) {
    INFO(ball);
    try {
      engine().consult(unique_module(), ":- throw(" + ball + ").\n", "attack.pl", 1);
      FAIL("the directive should have failed");
    } catch (const ConsultError& e) {
      check_no_internal_names(e);
    }
    CHECK_FALSE(exists(p));
    expect_query_refused("ok.\n", "throw(" + ball + ")", "", p);
  }
}

// ------------------------------------------------------------------ the database and the fast path

TEST_CASE("clauses with bodies cannot be asserted, so the fast path for KB predicates stays safe",
          "[sandbox][database]") {
  const std::string p = pwned_path();
  expect_refused(":- dynamic evil/0.\n:- assertz((evil :- " + touch(p) + ")).\n", "assertz", p);
  expect_refused(":- dynamic evil/0.\n:- C = (evil :- " + touch(p) + "), assertz(C).\n", "assertz",
                 p);
  expect_refused(":- dynamic evil/0.\n:- maplist(assertz, [(evil :- " + touch(p) + ")]).\n",
                 "assertz", p);
  expect_refused(":- dynamic evil/0.\n:- asserta((evil :- " + touch(p) + "), _).\n", "asserta", p);
  // facts only: the asserted predicate runs through the fast path and does nothing
  const std::string m = unique_module();
  engine().consult(m, ":- dynamic evil/1.\n:- assertz(evil(" + touch(p) + ")).\n", "attack.pl", 1);
  CHECK(engine().succeeds(m, "evil(_)"));
  CHECK_FALSE(exists(p));
}

TEST_CASE("directives may change only predicates the KB declared dynamic",
          "[sandbox][database][param]") {
  Engine& e = engine();
  // the generated facts of a domain: types, static facts and task parameters are static
  const std::string facts =
      ":- discontiguous(param/2).\nparam(target, c3).\n:- discontiguous(cell/1).\ncell(c1).\n"
      ":- discontiguous(wall/1).\n";
  const auto consult2 = [&](const std::string& m, const std::string& kb) {
    const std::vector<Source> sources{{facts, "<grid: facts>", 1}, {kb, "grid.rmdp", 10}};
    e.consult(m, sources);
  };
  for (const char* kb : {":- retract(param(target, _)).\n", ":- retractall(param(_, _)).\n",
                         ":- assertz(param(target, c1)).\n", ":- retract(cell(c1)).\n",
                         ":- assertz(wall(c1)).\n", ":- assertz(undeclared(1)).\n"}) {
    INFO(kb);
    const std::string m = unique_module();
    try {
      consult2(m, kb);
      FAIL("the directive should have been refused");
    } catch (const ConsultError& err) {
      INFO(err.what());
      CHECK(err.where().file == "grid.rmdp");
      CHECK(err.where().line == 10);
      CHECK_THAT(err.what(), Contains("only predicates declared dynamic"));
      check_no_internal_names(err);
    }
  }
  // declaring a generated predicate dynamic from another file is refused
  const std::string m = unique_module();
  try {
    consult2(m, ":- dynamic param/2.\n:- retract(param(target, _)).\n");
    FAIL("the dynamic declaration should have been refused");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK_THAT(err.what(), Contains("cannot declare param/2 dynamic"));
  }
  // the parameter is untouched, and a KB-declared dynamic predicate can be changed
  const std::string ok = unique_module();
  consult2(ok, ":- dynamic seen/1.\n:- assertz(seen(a)), retract(seen(a)), assertz(seen(b)).\n");
  CHECK(e.succeeds(ok, "param(target, c3)"));
  CHECK(e.succeeds(ok, "seen(b)"));
  // the static facts stay static for a later consult too
  CHECK_THROWS_AS(e.consult(ok, ":- retract(param(target, _)).\n", "later.pl", 1), ConsultError);
  CHECK(e.succeeds(ok, "param(target, c3)"));
}

TEST_CASE("directives cannot assert or retract fluents", "[sandbox][database]") {
  Engine& e = engine();
  const std::string m = unique_module();
  e.declare_dynamic(m, {"at/1"});
  try {
    e.consult(m, ":- dynamic at/1.\n:- assertz(at(c1)).\n", "f.pl", 1);
    FAIL("asserting a fluent should have been refused");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK_THAT(err.what(), Contains("at/1") && Contains("fluent"));
  }
  CHECK_FALSE(e.succeeds(m, "at(_)"));
}

// ------------------------------------------------------------------ meta-calls of constructed
// goals

TEST_CASE("goals constructed at run time are refused wherever they are called", "[sandbox][meta]") {
  const std::string p = pwned_path();
  const std::string t = touch(p);
  const std::vector<std::string> attacks{
      ":- G =.. [shell, 'touch " + p + "'], call(G).\n",
      ":- atom_to_term(\"" + t + "\", G, _), call(G).\n",
      ":- term_string(G, \"" + t + "\"), G.\n",
      ":- findall(x, G, _), G = " + t + ".\n",
      ":- forall(member(G, [" + t + "]), call(G)).\n",
      ":- aggregate_all(count, (member(G, [" + t + "]), G), _).\n",
      ":- setof(x, G^(member(G, [" + t + "]), G), _).\n",
      ":- maplist([G]>>call(G), [" + t + "]).\n",
      ":- maplist(call, [" + t + "]).\n",
      ":- Cl = shell, call(Cl, 'touch " + p + "').\n",
      ":- foldl([G, A, A]>>G, [" + t + "], x, _).\n",
      "run(G) :- call(G).\n",
      ":- string_to_atom(\"" + t + "\", A), term_to_atom(G, A), ignore(G).\n",
      ":- phrase(G, []), G = {" + t + "}.\n",
      ":- with_output_to(string(_), G), G = " + t + ".\n",
  };
  for (const auto& a : attacks) expect_refused(a, "", p);
}

// ------------------------------------------------------------------ global engine state

TEST_CASE("global engine state cannot be changed at run time", "[sandbox][global]") {
  const std::string p = pwned_path();
  expect_refused(":- set_prolog_flag(stack_limit, 100000000000).\n", "set_prolog_flag", p);
  expect_refused("p :- set_prolog_flag(occurs_check, error).\n", "set_prolog_flag", p);
  expect_refused(":- set_prolog_stack(global, limit(100000)).\n", "set_prolog_stack", p);
  expect_refused(":- op(700, xfx, ===>), true.\n", "op/3", p);
  expect_refused(":- nb_setval(k, 1).\n", "nb_setval", p);
  expect_refused(":- b_setval(k, 1).\n", "b_setval", p);
  expect_refused(":- tabled_call(true).\n", "tabled_call/1", p);
  expect_refused(":- abolish_all_tables.\n", "abolish_all_tables/0", p);
  expect_refused("p :- tnot(q).\nq.\n", "tnot/1", p);
  expect_refused(":- undo(true).\n", "undo/1", p);
  expect_refused(":- setup_call_cleanup(true, true, true).\n", "setup_call_cleanup/3", p);
  expect_refused("p :- call_cleanup(true, true).\n", "call_cleanup/2", p);
  expect_refused(":- initialization(use_module(library(process))).\n", "use_module/1", p);
  expect_refused(":- use_module(library(process), []), true.\n", "use_module/2", p);
  expect_refused("p :- ensure_loaded(library(lists)).\n", "ensure_loaded/1", p);
  expect_query_refused("ok.\n", "use_module(library(process))", "use_module/1", p);
  expect_query_refused("ok.\n", "set_prolog_flag(stack_limit, 100000000000)", "set_prolog_flag", p);
}

TEST_CASE("abort is refused, not reported as an exceeded time limit", "[sandbox][abort]") {
  const std::string p = pwned_path();
  expect_refused(":- abort.\n", "abort/0", p);
  expect_refused("stop :- abort.\n", "abort/0", p);
  expect_query_refused("ok.\n", "abort", "abort/0", p);
  const std::string m = unique_module();
  engine().consult(m, "ok.\n", "a.pl", 1);
  try {
    (void)engine().query_all(m, "abort");
  } catch (const QueryError& e) {
    CHECK(e.kind() == ErrorKind::sandbox);
    CHECK_THAT(e.what(), !Contains("time limit"));
  }
}

// ------------------------------------------------------------------ the time limit cannot be
// caught

TEST_CASE("catch/3 in KB code cannot catch the time limit", "[limits][catch]") {
  Engine& e = engine();
  const std::string m = unique_module();
  e.consult(m,
            "loop :- loop.\n"                                                         // 1
            "retry :- catch(loop, _, retry).\n"                                       // 2
            "again :- catch(loop, E, (E == time_limit_exceeded -> again ; true)).\n"  // 3
            "bt :- catch_with_backtrace(loop, _, bt).\n"                              // 4
            "deep :- findall(x, catch(loop, _, deep), _).\n"                          // 5
            "lam :- maplist([_]>>catch(loop, _, lam), [1]).\n"                        // 6
            "swallow :- catch(loop, _, true), swallow.\n"                             // 7
            "stack(L) :- catch(grow([x|L]), _, stack(L)).\n"                          // 8
            "grow(L) :- grow([x|L]).\n"                                               // 9
            "ok.\n",
            "retry.pl", 1);
  QueryOptions lim;
  lim.time_limit = 1000ms;
  for (const char* goal :
       {"retry", "again", "bt", "deep", "lam", "swallow", "catch(loop, _, retry)",
        "phrase(({catch(loop, _, retry)}, [a]), [a])"}) {
    INFO(goal);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)e.query_all(m, goal, lim);
      FAIL("the query should have exceeded its time limit");
    } catch (const LimitExceeded& err) {
      INFO(err.what());
      CHECK(err.kind() == ErrorKind::time_limit);
      CHECK_THAT(err.what(), Contains("time limit of 1.0 s exceeded"));
      check_no_internal_names(err);
    }
    CHECK(seconds_since(t0) < 2.0);
    CHECK(e.succeeds(m, "ok"));
  }
  // a stack overflow cannot be caught and retried either
  QueryOptions small;
  small.time_limit = 10000ms;
  small.stack_limit_bytes = std::size_t{16} << 20;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)e.query_all(m, "stack([])", small);
    FAIL("the query should have exceeded its stack limit");
  } catch (const LimitExceeded& err) {
    INFO(err.what());
    CHECK(err.kind() == ErrorKind::stack_limit);
  }
  CHECK(seconds_since(t0) < 5.0);
  // ordinary exceptions are still caught
  CHECK(e.succeeds(m, "catch(throw(my_error), my_error, true)"));
  CHECK(e.succeeds(m, "catch(atom_length(_, _), error(instantiation_error, _), true)"));
  CHECK_THROWS_AS(e.query_all(m, "catch(throw(a), b, true)"), QueryError);
}

TEST_CASE("catch/3 in a goal directive cannot catch the time limit", "[limits][catch]") {
  QueryOptions lim;
  lim.time_limit = 1000ms;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    engine().consult(unique_module(),
                     "loop :- loop.\nretry :- catch(loop, _, retry).\n:- initialization(retry).\n",
                     "d.pl", 1, lim);
    FAIL("the directive should have exceeded its time limit");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK(err.kind() == ErrorKind::time_limit);
    CHECK(err.where().line == 3);
  }
  CHECK(seconds_since(t0) < 2.0);
}

TEST_CASE("catch/3 cannot be called through call/N, so its rewriting cannot be bypassed",
          "[sandbox][catch]") {
  const std::string p = pwned_path();
  expect_refused("r :- call(catch, loop, _, r).\nloop :- loop.\n", "catch/3", p);
  expect_refused("r :- maplist(catch(loop, _), [r]).\nloop :- loop.\n", "catch/3", p);
}

TEST_CASE("the time limit covers reading and checking a knowledge base", "[limits][consult]") {
  // 300,000 clauses take well over 50 ms to read and check
  std::string text;
  for (int i = 0; i < 300000; ++i)
    text += "p" + std::to_string(i % 1000) + "(" + std::to_string(i) + ") :- true, \\+ fail.\n";
  QueryOptions lim;
  lim.time_limit = 50ms;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    engine().consult(unique_module(), text, "big.pl", 1, lim);
    FAIL("loading should have exceeded the time limit");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK(err.kind() == ErrorKind::time_limit);
    CHECK_THAT(err.what(), Contains("while loading the knowledge base"));
    CHECK(err.where().file == "big.pl");
    CHECK(err.where().line > 0);
    check_no_internal_names(err);
  }
#if defined(__SANITIZE_ADDRESS__)
  CHECK(seconds_since(t0) < 10.0);  // instrumented code reads and checks several times slower
#else
  CHECK(seconds_since(t0) < 1.05);
#endif
}

// ------------------------------------------------------------------ expensive builtins

TEST_CASE("builtins that could run for long in one call are refused within the time limit",
          "[limits][builtins]") {
  Engine& e = engine();
  const std::string m = unique_module();
  e.consult(m,
            "double(0, x) :- !.\n"
            "double(N, A) :- N1 is N - 1, double(N1, B), atom_concat(B, B, A).\n"
            "big(X) :- X is 7^1000000000.\n"
            "ok.\n",
            "big.pl", 1);
  QueryOptions lim;
  lim.time_limit = 5000ms;
  const std::vector<std::pair<std::string, std::string>> attacks{
      {"X is 7^1000000000", "bits"},
      {"E = 7^1000000000, X is E", "bits"},
      {"B = 7, X is B ** 1000000000", "bits"},
      {"X is 1 << 1000000000", "bits"},
      {"7^1000000000 > 1", "bits"},
      {"big(_)", "bits"},
      {"findall(X, X is 7^1000000000, _)", "bits"},
      {"catch(X is 7^1000000000, _, true)", "bits"},
      {"format(atom(_), '~*c', [1000000000, 0'x])", "count"},
      {"format(atom(_), '~1000000000|', [])", "count"},
      {"with_output_to(string(_), format('~*c', [1000000000, 0'x]))", "count"},
      {"double(30, _)", "characters"},
      {"findall(abcdefghij, between(1, 200000, _), L), atomic_list_concat(L, _)", "characters"},
      {"findall(0'x, between(1, 1100000, _), L), atom_codes(_, L)", "characters"},
      {"findall(0'1, between(1, 200000, _), L), number_codes(_, L)", "characters"},
      {"numlist(1, 2000000, L), msort(L, _)", "elements"},
      {"numlist(1, 2000000, L), sort(0, @>=, L, _)", "elements"},
      {"X0 = f(a, a), numlist(1, 40, Ns), foldl([_, A, B]>>(B = f(A, A)), Ns, X0, X), "
       "term_to_atom(X, _)",
       "nodes"},
      {"X0 = f(a, a), numlist(1, 40, Ns), foldl([_, A, B]>>(B = f(A, A)), Ns, X0, X), "
       "format(atom(_), '~w', [X])",
       "nodes"},
  };
  for (const auto& [goal, fragment] : attacks) {
    INFO(goal);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)e.query_all(m, goal, lim);
      FAIL("the query should have been refused");
    } catch (const QueryError& err) {
      INFO(err.what());
      CHECK(err.kind() == ErrorKind::runtime);
      CHECK_THAT(err.what(), Contains(fragment) && Contains("limit"));
      check_no_internal_names(err);
    }
    CHECK(seconds_since(t0) < 6.0);
  }
  // normal use is unchanged
  auto s = e.query_all(m,
                       "X is 2^10 + 3 * 4, Y is 7 ** 2, Z is 1 << 3, X > Y, atom_concat(a, b, A), "
                       "format(atom(F), '~*c~w', [3, 0'x, y]), msort([b, a], L)");
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "X").as_integer() == 1036);
  CHECK(s.at(0, "Y").as_integer() == 49);
  CHECK(s.at(0, "Z").as_integer() == 8);
  CHECK(s.at(0, "A") == Value::atom("ab"));
  CHECK(s.at(0, "F") == Value::atom("xxxy"));
  CHECK(s.at(0, "L").to_string() == "[a, b]");
  // an unknown arithmetic function is still reported when the clause is loaded
  try {
    e.consult(unique_module(), "bad(X) :- X is foo + 1.\n", "bad.pl", 1);
    FAIL("the clause should have been refused");
  } catch (const ConsultError& ce) {
    CHECK(ce.where().line == 1);
    CHECK_THAT(ce.what(), Contains("foo"));
  }
  // the bounded builtins cannot be reached through call/N
  const std::string p = pwned_path();
  expect_refused("p(L) :- maplist(format('~w'), L).\n", "format/2", p);
  expect_refused("p(X) :- call(is, X, 7^1000000000).\n", "(is)/2", p);
}

// ------------------------------------------------------------------ linear checking and loading

TEST_CASE("checking long conjunctions and negation chains and loading many blocks is linear",
          "[sandbox][size]") {
  // Each takes about 1.5 s of CPU time (quadratic before: a 20,000-goal conjunction took 18 s,
  // 20,000 blocks 50 s).  CPU time, not wall time, so that a loaded test machine does not matter;
  // the bound is generous.
  Engine& e = engine();
  QueryOptions unlimited;
  unlimited.time_limit = 0ms;
  const auto cpu = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };

  std::string conj = ":- ";
  for (int i = 0; i < 100000; ++i) conj += (i ? ", atom(a" : "atom(a") + std::to_string(i) + ")";
  conj += ".\n";
  double c0 = cpu();
  e.consult(unique_module(), conj, "conj.pl", 1, unlimited);
  INFO("100,000-goal conjunction: " << cpu() - c0 << " s CPU");
  CHECK(cpu() - c0 < 10.0);

  // A negation chain nests (each \+ is one level): 900 levels check quickly, 5,000 are refused
  // by the nesting limit before any check runs.
  const auto negations = [](int n) {
    std::string neg = "p :- ";
    for (int i = 0; i < n; ++i) neg += "\\+ ";
    return neg + "fail.\n";
  };
  c0 = cpu();
  e.consult(unique_module(), negations(900), "neg.pl", 1, unlimited);
  CHECK(cpu() - c0 < 10.0);
  CHECK_THROWS_WITH(e.consult(unique_module(), negations(5000), "neg.pl", 1, unlimited),
                    Contains("nested more than 1,000 levels"));

  std::vector<std::string> texts;
  for (int i = 0; i < 20000; ++i)
    texts.push_back("p" + std::to_string(i) + "(" + std::to_string(i) + ") :- true.\n");
  std::vector<Source> sources;
  for (int i = 0; i < 20000; ++i)
    sources.push_back({texts[static_cast<std::size_t>(i)], "blocks.rmdp", i + 1});
  const std::string m = unique_module();
  c0 = cpu();
  e.consult(m, sources, unlimited);
  INFO("20,000 blocks: " << cpu() - c0 << " s CPU");
  CHECK(cpu() - c0 < 10.0);
  CHECK(e.succeeds(m, "p19999(19999)"));
}

TEST_CASE("a clause for a builtin is refused without naming system helpers", "[messages]") {
  try {
    engine().consult(unique_module(), "atom(x).\n", "b.pl", 1);
    FAIL("defining atom/1 should have been refused");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK_THAT(err.what(), Contains("cannot define atom/1") && !Contains("'$"));
  }
}

TEST_CASE("runtime errors do not name the knowledge base's module", "[messages]") {
  Engine& e = engine();
  const std::string m = unique_module();
  e.consult(m, "bad(X) :- atom_length(X, _).\n", "m.pl", 1);
  try {
    (void)e.query_all(m, "bad(_)");
    FAIL("the query should have raised an error");
  } catch (const QueryError& err) {
    INFO(err.what());
    CHECK_THAT(err.what(), Contains("instantiated"));
    check_no_internal_names(err);
  }
}

TEST_CASE("a format that is bound but not ground is refused within the time limit",
          "[sandbox][format][limits]") {
  // A fuzzer's query: the bytes that are not UTF-8 are read as Latin-1 letters, so it reads as
  // Epar = 'ÿb', format(V1 - V2 = 'ÿ') with two long variable names.  Left to itself, the
  // sandbox searches such a format for ~@ without end.
  std::string query =
      "Epar=\xff"
      "b,format(";
  query += std::string(60, '\xcb');
  query += "\xe9\x93\x9e\xdd\xc1\xc1\xc1\xc1\xc1 -Epar\xff=\xff).\n";
  Engine& e = engine();
  const std::string m = unique_module();
  e.consult(m, "p.\n", "m.pl", 1);
  QueryOptions lim;
  lim.time_limit = 250ms;
  for (const std::string& q :
       {query, std::string("format(f(_))"), std::string("format([0'~|T], [true]), T = \"@\""),
        std::string("call(format, f(_), [])"), std::string("format(atom(_), [0'a, _], [])")}) {
    INFO(q);
    // through call/N the sandbox does not know the format at all
    const std::string why = q.rfind("call(", 0) == 0 ? "only known at run time"
                                                     : "format text that is only partly known";
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)e.query_all(m, q, lim);
      FAIL("the query should have been refused");
    } catch (const QueryError& err) {
      INFO(err.what());
      CHECK(err.kind() == ErrorKind::sandbox);
      CHECK_THAT(err.what(), Contains(why));
      check_no_internal_names(err);
    }
    CHECK(seconds_since(t0) < 1.25);
  }
  // the same in a clause body, and an unaffected format
  const auto t0 = std::chrono::steady_clock::now();
  try {
    e.consult(unique_module(), "ok.\nshow(C) :- format([C], []).\n", "f.pl", 1, lim);
    FAIL("the clause should have been refused");
  } catch (const ConsultError& err) {
    INFO(err.what());
    CHECK(err.kind() == ErrorKind::sandbox);
    CHECK(err.where().line == 2);
    CHECK_THAT(err.what(), Contains("only partly known"));
  }
  CHECK(seconds_since(t0) < 1.25);
  CHECK(e.succeeds(m, "format(atom(A), \"~w-~a\", [f(_), b]), sub_atom(A, _, _, 0, '-b')", lim));
}

TEST_CASE("reading and checking a query run under its time limit", "[limits][query]") {
  // a list of 1,000,000 elements takes well over 50 ms to read and check; the query then fails
  // at once
  std::string query = "fail, X = [0";
  for (int i = 1; i < 1000000; ++i) query += "," + std::to_string(i % 1000);
  query += "]";
  Engine& e = engine();
  const std::string m = unique_module();
  e.consult(m, "p.\n", "m.pl", 1);
  QueryOptions lim;
  lim.time_limit = 50ms;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)e.query_all(m, query, lim);
    FAIL("reading the query should have exceeded the time limit");
  } catch (const LimitExceeded& err) {
    CHECK(err.kind() == ErrorKind::time_limit);
    CHECK_THAT(err.what(), Contains("time limit of 0.05 s exceeded in `fail, X = [0,1,2"));
    check_no_internal_names(err);
  }
#if defined(__SANITIZE_ADDRESS__)
  CHECK(seconds_since(t0) < 10.0);  // instrumented code reads and checks several times slower
#else
  CHECK(seconds_since(t0) < 1.05);
#endif
}
