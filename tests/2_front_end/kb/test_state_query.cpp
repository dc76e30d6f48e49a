// Tests for rmdp::kb::StateQuery: assert a state's fluents, derive, retract (Catch2 2.13).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;

namespace {

Engine& engine() {
  return Engine::instance();
}

}  // namespace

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

namespace {

// The answers of one state as text: its atoms, then its terms.
std::vector<std::string> text_of(Engine& e, const std::vector<GroundAtom>& atoms,
                                 const std::vector<Value>& terms) {
  std::vector<std::string> text;
  for (const GroundAtom& g : atoms) text.push_back(e.to_string(g));
  for (const Value& v : terms) text.push_back("term " + v.to_string());
  return text;
}

// A knowledge base whose answers show the clause order of the fluents (first/1), report terms
// that are not flat atoms (cost/1), raise an error in one state (broken/0) and loop in another
// (stuck/0), take some 50 ms of work (slow/0), or answer an integer beyond 64 bits (huge/1).
const char* batch_kb =
    ":- dynamic at/1.\n"
    ":- dynamic holding/1.\n"
    "first(X) :- at(X), !.\n"
    "here(X) :- at(X).\n"
    "carries(K) :- holding(K).\n"
    "cost(c(N, [K])) :- holding(K), aggregate_all(count, at(_), N0), N is N0 / 2.\n"
    "pair(X, 7) :- at(X), holding(_).\n"
    "empty :- \\+ at(_), \\+ holding(_).\n"
    "broken :- at(bad), atom_length(_, _).\n"
    "huge(X) :- at(big), X is 2 ** 70.\n"
    "slow :- at(slow), \\+ (between(1, 200000, X), X < 0).\n"
    "stuck :- at(loop), stuck_(0).\n"
    "stuck_(N) :- N1 is N + 1, stuck_(N1).\n";

}  // namespace

TEST_CASE("a batch of states answers each state as evaluating it alone does", "[state][batch]") {
  Engine& e = engine();
  e.consult("kb_batch", batch_kb, "batch.pl", 1);
  StateQuery q = e.state_query("kb_batch", {"at/1", "holding/1"},
                               {"first/1", "here/1", "carries/1", "cost/1", "pair/2", "empty/0"});
  const Symbol at = e.symbol("at"), holding = e.symbol("holding");
  const auto a = [&](const char* c) { return GroundAtom{at, {e.symbol(c)}}; };
  const auto h = [&](const char* k) { return GroundAtom{holding, {e.symbol(k)}}; };
  // Consecutive states that keep one fluent and change the other, repeat a state, reorder the
  // facts of a fluent (first/1 sees the new order), drop every fact, and mix integers in.
  const std::vector<std::vector<GroundAtom>> states{
      {a("p"), a("q"), h("k1")},
      {a("p"), a("q"), h("k2")},
      {a("q"), a("p"), h("k2")},
      {a("q"), a("p"), h("k2")},
      {},
      {h("k1"), a("r")},
      {GroundAtom{at, {Constant::integer(-3)}}, GroundAtom{at, {Constant::integer(12)}}},
      {a("r")},
  };
  std::vector<GroundAtom> atoms;
  std::vector<std::size_t> ends;
  for (const auto& st : states) {
    atoms.insert(atoms.end(), st.begin(), st.end());
    ends.push_back(atoms.size());
  }
  std::vector<StateAnswers> batch;
  q.evaluate(atoms, ends, batch);
  REQUIRE(batch.size() == states.size());
  std::vector<std::vector<std::string>> alone;
  for (std::size_t i = 0; i < states.size(); ++i) {
    std::vector<GroundAtom> one;
    std::vector<Value> terms;
    q.evaluate(states[i], one, terms);
    alone.push_back(text_of(e, one, terms));
    INFO("state " << i);
    CHECK(text_of(e, batch[i].atoms, batch[i].terms) == alone.back());
  }
  // What the states answer, so that the comparison above cannot pass on empty answers.
  using Texts = std::vector<std::string>;
  CHECK(alone[0] == Texts{"carries(k1)", "first(p)", "here(p)", "here(q)", "pair(p, 7)",
                          "pair(q, 7)", "term cost(c(1, [k1]))"});
  CHECK(alone[2] == Texts{"carries(k2)", "first(q)", "here(p)", "here(q)", "pair(p, 7)",
                          "pair(q, 7)", "term cost(c(1, [k2]))"});
  CHECK(alone[3] == alone[2]);
  CHECK(alone[4] == Texts{"empty"});
  CHECK(alone[5] ==
        Texts{"carries(k1)", "first(r)", "here(r)", "pair(r, 7)", "term cost(c(0.5, [k1]))"});
  CHECK(alone[6] == Texts{"first(-3)", "here(-3)", "here(12)"});
  CHECK(alone[7] == Texts{"first(r)", "here(r)"});
  // Every fluent is retracted after the batch; a second batch into the same vector replaces the
  // answers of the first, fewer states included.
  CHECK_FALSE(e.succeeds("kb_batch", "at(_)"));
  CHECK_FALSE(e.succeeds("kb_batch", "holding(_)"));
  const std::vector<std::size_t> two{ends[5] - ends[4], ends[6] - ends[4]};
  q.evaluate(std::span<const GroundAtom>(atoms).subspan(ends[4], two.back()), two, batch);
  REQUIRE(batch.size() == 2);
  CHECK(text_of(e, batch[0].atoms, batch[0].terms) == alone[5]);
  CHECK(text_of(e, batch[1].atoms, batch[1].terms) == alone[6]);
  std::vector<StateAnswers> none{StateAnswers{}};
  q.evaluate({}, std::span<const std::size_t>{}, none);
  CHECK(none.empty());
}

TEST_CASE("a batch of states stops at the first state that raises an error", "[state][batch]") {
  Engine& e = engine();
  static const bool consulted = (e.consult("kb_batch_err", batch_kb, "batch.pl", 1), true);
  REQUIRE(consulted);
  StateQuery q = e.state_query("kb_batch_err", {"at/1", "holding/1"},
                               {"here/1", "carries/1", "broken/0", "huge/1", "slow/0", "stuck/0"});
  const Symbol at = e.symbol("at"), holding = e.symbol("holding");
  const auto a = [&](const char* c) { return GroundAtom{at, {e.symbol(c)}}; };
  const auto h = [&](const char* k) { return GroundAtom{holding, {e.symbol(k)}}; };
  const auto batch_of = [](const std::vector<std::vector<GroundAtom>>& states,
                           std::vector<GroundAtom>& atoms, std::vector<std::size_t>& ends) {
    for (const auto& st : states) {
      atoms.insert(atoms.end(), st.begin(), st.end());
      ends.push_back(atoms.size());
    }
  };
  SECTION("an error in the third state") {
    std::vector<GroundAtom> atoms;
    std::vector<std::size_t> ends;
    batch_of({{a("p"), h("k1")}, {a("q"), h("k1")}, {a("bad")}, {a("r")}}, atoms, ends);
    std::vector<StateAnswers> out;
    try {
      q.evaluate(atoms, ends, out);
      FAIL("the batch did not raise the error of state 2");
    } catch (const QueryError& err) {
      INFO(err.what());
      CHECK(err.kind() != ErrorKind::time_limit);
      CHECK_THAT(err.what(), Catch::Contains("nstantiat"));
    }
    REQUIRE(out.size() == 2);
    CHECK(text_of(e, out[0].atoms, out[0].terms) ==
          std::vector<std::string>{"carries(k1)", "here(p)"});
    CHECK(text_of(e, out[1].atoms, out[1].terms) ==
          std::vector<std::string>{"carries(k1)", "here(q)"});
    CHECK_FALSE(e.succeeds("kb_batch_err", "at(_)"));
  }
  SECTION("an error in the first state") {
    std::vector<GroundAtom> atoms;
    std::vector<std::size_t> ends;
    batch_of({{a("bad")}, {a("r")}}, atoms, ends);
    std::vector<StateAnswers> out(3);
    CHECK_THROWS_AS(q.evaluate(atoms, ends, out), QueryError);
    CHECK(out.empty());
  }
  SECTION("an answer that is no 64-bit integer is the error of its state") {
    std::vector<GroundAtom> atoms;
    std::vector<std::size_t> ends;
    batch_of({{a("p")}, {a("big")}, {a("r")}}, atoms, ends);
    std::vector<StateAnswers> out;
    try {
      q.evaluate(atoms, ends, out);
      FAIL("the batch read huge(2 ** 70) as a flat atom");
    } catch (const QueryError& err) {
      INFO(err.what());
      CHECK_THAT(err.what(), Catch::Contains("not flat and ground"));
    }
    REQUIRE(out.size() == 1);
    CHECK(text_of(e, out[0].atoms, out[0].terms) == std::vector<std::string>{"here(p)"});
  }
  SECTION("the time limit applies to each state and names the query") {
    // 25 slow states take more than the limit of 1 s together, each well inside it; only the
    // looping state after them exceeds it.
    QueryOptions limit;
    limit.time_limit = 1s;
    std::vector<GroundAtom> atoms;
    std::vector<std::size_t> ends;
    std::vector<std::vector<GroundAtom>> states(25, {a("slow"), h("k1")});
    states.push_back({a("loop")});
    batch_of(states, atoms, ends);
    std::vector<StateAnswers> out;
    try {
      q.evaluate(atoms, ends, out, limit);
      FAIL("the looping state did not exceed the time limit");
    } catch (const QueryError& err) {
      INFO(err.what());
      CHECK(err.kind() == ErrorKind::time_limit);
      CHECK_THAT(err.what(), Catch::Contains("state query"));
    }
    REQUIRE(out.size() == 25);
    CHECK(text_of(e, out[24].atoms, out[24].terms) ==
          std::vector<std::string>{"slow", "carries(k1)", "here(slow)"});
    CHECK_FALSE(e.succeeds("kb_batch_err", "at(_)"));
    // The engine goes on: the next batch answers.
    out.clear();
    q.evaluate(std::span<const GroundAtom>(atoms).first(2),
               std::span<const std::size_t>(ends).first(1), out, limit);
    REQUIRE(out.size() == 1);
    CHECK(text_of(e, out[0].atoms, out[0].terms) ==
          std::vector<std::string>{"slow", "carries(k1)", "here(slow)"});
  }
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
