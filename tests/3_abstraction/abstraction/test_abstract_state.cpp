#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "models.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
using Catch::Matchers::Contains;

namespace {

std::string canonical(const std::string& text, const model::Vocabulary& v) {
  return to_string(canonical_form(parse_abstract_state(text, v), v), v);
}
std::string core_text(const std::string& text, const model::Vocabulary& v) {
  return to_string(core_of(parse_abstract_state(text, v), v), v);
}
std::string parse_error(const std::string& text, const model::Vocabulary& v) {
  try {
    parse_abstract_state(text, v);
  } catch (const AbstractionError& e) {
    return e.what();
  }
  return "no error";
}

// p/2, q/1 over one type t with constants a..h: enough for symmetric structures.
std::shared_ptr<model::Vocabulary> graph_vocabulary() {
  auto v = std::make_shared<model::Vocabulary>();
  const auto t = v->add_type("t");
  for (const char* c : {"a", "b", "c", "d", "e", "f", "g", "h"}) v->add_constant(c, t);
  v->add_predicate("p", model::PredicateKind::state, {t, t});
  v->add_predicate("q", model::PredicateKind::state, {t});
  v->add_predicate("r", model::PredicateKind::state, {t, t, t});
  return v;
}

}  // namespace

TEST_CASE("variables are named X, Y, Z, W, V, U, then X1, X2, ...", "[abstract_state]") {
  CHECK(variable_name(0) == "X");
  CHECK(variable_name(5) == "U");
  CHECK(variable_name(6) == "X1");
  CHECK(variable_name(7) == "X2");
  CHECK(variable_name(20) == "X15");
}

TEST_CASE("the paper's sigma_1 of Section 5.1 prints exactly as in the paper", "[abstract_state]") {
  for (int order : {0, 1}) {
    const auto v = test::navigation_vocabulary(order);
    // Written with other variable names and in another order: the canonical form is the paper's.
    CHECK(canonical("nearGoal ∧ appGoal(D) ∧ seeDoor(D) ∧ inRoom(R)", *v) ==
          "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal");
    CHECK(canonical("appGoal(A) ∧ inRoom(B) ∧ seeDoor(A)", *v) ==
          "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
    CHECK(canonical("⊤", *v) == "⊤");
    CHECK(canonical("nearGoal", *v) == "nearGoal");
    CHECK(canonical("seeDoor(Q) ∧ inCorridor(P) ∧ seeDoor(d2)", *v) ==
          "inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(d2)");
  }
}

TEST_CASE("printing and parsing round-trip, with types where positions do not imply them",
          "[abstract_state]") {
  const auto v = test::navigation_vocabulary();
  // appGoal takes an object: a room variable that only occurs there is annotated.
  const std::string annotated = canonical("appGoal(Z:room) ∧ seeDoor(Y)", *v);
  CHECK_THAT(annotated, Contains(":room"));
  CHECK(canonical(annotated, *v) == annotated);
  const AbstractState s = parse_abstract_state(annotated, *v);
  CHECK(v->type(s.variable_types[0]).name + v->type(s.variable_types[1]).name != "");
  // Distinct types give distinct abstract states, even where they would print alike untyped.
  CHECK(canonical("appGoal(X:room)", *v) != canonical("appGoal(X:door)", *v));
  CHECK(canonical("appGoal(X:door) ∧ seeDoor(X)", *v) == "seeDoor(X) ∧ appGoal(X)");
  CHECK(canonical("inRoom(X) & seeDoor(Y) /\\ appGoal(Y)", *v) ==
        "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
}

TEST_CASE("parse errors name the offending item", "[abstract_state][errors]") {
  const auto v = test::navigation_vocabulary();
  CHECK_THAT(parse_error("inRoom(X) ∧ flies(Y)", *v),
             Contains("unknown predicate 'flies' at column 13"));
  CHECK_THAT(parse_error("inRoom(r9)", *v), Contains("unknown constant 'r9'"));
  CHECK_THAT(parse_error("inRoom(d1)", *v), Contains("must be of type 'room'"));
  CHECK_THAT(parse_error("inRoom(X, Y)", *v), Contains("has arity 1"));
  CHECK_THAT(parse_error("inRoom(X) seeDoor(Y)", *v), Contains("expected '∧'"));
  CHECK_THAT(parse_error("goToEmptyAppGoal", *v), Contains("action predicate"));
  CHECK_THAT(parse_error("appGoal(X:planet)", *v), Contains("unknown type 'planet'"));
  CHECK_THAT(parse_error("inRoom(X) ∧ seeDoor(X)", *v), Contains("unrelated types"));
  CHECK_THAT(parse_error("", *v), Contains("empty"));
}

TEST_CASE("abstract actions print and parse with fresh variables", "[abstract_state]") {
  const auto v = test::navigation_vocabulary();
  const AbstractAction a = parse_abstract_action("goToDoorAppGoal(D)", *v);
  CHECK(to_string(a, *v) == "goToDoorAppGoal(X)");
  CHECK(to_string(parse_abstract_action("goToEmptyAppGoal", *v), *v) == "goToEmptyAppGoal");
  CHECK(to_string(parse_abstract_action("goToDoorAppGoal(d1)", *v), *v) == "goToDoorAppGoal(d1)");
  CHECK_THROWS_AS(parse_abstract_action("inRoom(X)", *v), AbstractionError);
}

TEST_CASE("canonical forms identify exactly the variants", "[abstract_state][canonical]") {
  const auto v = graph_vocabulary();
  // A directed 4-cycle and its relabellings are variants; a path of the same size is not.
  const std::string cycle = canonical("p(A, B) ∧ p(B, C) ∧ p(C, D) ∧ p(D, A)", *v);
  CHECK(canonical("p(D, A) ∧ p(B, C) ∧ p(A, B) ∧ p(C, D)", *v) == cycle);
  CHECK(canonical("p(Q, R) ∧ p(S, P) ∧ p(R, S) ∧ p(P, Q)", *v) == cycle);
  CHECK(canonical("p(A, B) ∧ p(B, C) ∧ p(C, D) ∧ p(A, D)", *v) != cycle);
  CHECK(cycle == "p(X, Y) ∧ p(Z, X) ∧ p(W, Z) ∧ p(Y, W)");  // variables named as they appear
  // Two 3-cycles vs one 6-cycle: colour refinement alone cannot tell them apart.
  const std::string two = canonical("p(A,B) ∧ p(B,C) ∧ p(C,A) ∧ p(D,E) ∧ p(E,F) ∧ p(F,D)", *v);
  const std::string six = canonical("p(A,B) ∧ p(B,C) ∧ p(C,D) ∧ p(D,E) ∧ p(E,F) ∧ p(F,A)", *v);
  CHECK(two != six);
  CHECK(canonical("p(D,E) ∧ p(A,B) ∧ p(F,D) ∧ p(C,A) ∧ p(E,F) ∧ p(B,C)", *v) == two);
  // Constants are kept and anchor the labelling.
  CHECK(canonical("p(A, a) ∧ q(A)", *v) == "p(X, a) ∧ q(X)");
  CHECK(canonical("p(A, a) ∧ q(B)", *v) != canonical("p(A, a) ∧ q(A)", *v));
  CHECK(are_variants(parse_abstract_state("r(A, B, C) ∧ q(A)", *v),
                     parse_abstract_state("q(Z) ∧ r(Z, Y, X)", *v), *v));
  CHECK_FALSE(are_variants(parse_abstract_state("r(A, B, C) ∧ q(A)", *v),
                           parse_abstract_state("q(Z) ∧ r(Y, Z, X)", *v), *v));
  // Duplicate atoms are merged.
  CHECK(canonical("q(A) ∧ q(A)", *v) == "q(X)");
}

TEST_CASE("random relabellings of random conjunctions have one canonical form",
          "[abstract_state][canonical]") {
  const auto v = graph_vocabulary();
  std::mt19937_64 gen(7);
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint32_t k = 1 + static_cast<std::uint32_t>(gen() % 7);
    AbstractState s;
    s.variable_types.assign(k, 0);
    const int m = 1 + static_cast<int>(gen() % 9);
    for (int i = 0; i < m; ++i) {
      const rmdp::PredicateId p = static_cast<rmdp::PredicateId>(gen() % 3);
      AbstractAtom a{p, {}};
      for (std::size_t j = 0; j < v->predicate(p).arity(); ++j)
        a.arguments.push_back(gen() % 5 == 0
                                  ? Term::constant(static_cast<rmdp::ConstantId>(gen() % 2))
                                  : Term::variable(static_cast<std::uint32_t>(gen() % k)));
      s.atoms.push_back(a);
    }
    // Keep only variables that occur (renumbered), as a state abstraction would produce.
    std::vector<std::uint32_t> used;
    for (const auto& a : s.atoms)
      for (const auto& t : a.arguments)
        if (t.is_variable && std::find(used.begin(), used.end(), t.index) == used.end())
          used.push_back(t.index);
    for (auto& a : s.atoms)
      for (auto& t : a.arguments)
        if (t.is_variable)
          t.index = static_cast<std::uint32_t>(std::find(used.begin(), used.end(), t.index) -
                                               used.begin());
    s.variable_types.assign(used.size(), 0);
    const AbstractState c = canonical_form(s, *v);
    // A random renaming and shuffling of atoms.
    std::vector<std::uint32_t> perm(used.size());
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), gen);
    AbstractState r = s;
    for (auto& a : r.atoms)
      for (auto& t : a.arguments)
        if (t.is_variable) t.index = perm[t.index];
    std::shuffle(r.atoms.begin(), r.atoms.end(), gen);
    INFO(to_string(s, *v));
    CHECK(canonical_form(r, *v) == c);
    CHECK(canonical_form(c, *v) == c);
    CHECK(to_string(canonical_form(parse_abstract_state(to_string(c, *v), *v), *v), *v) ==
          to_string(c, *v));
  }
}

TEST_CASE("the core under theta-subsumption", "[abstract_state][core]") {
  const auto v = test::navigation_vocabulary();
  // A door seen twice, once approaching the goal: the bare seeDoor(Z) folds onto seeDoor(Y).
  CHECK(core_text("seeDoor(Y) ∧ seeDoor(Z) ∧ appGoal(Y)", *v) == "seeDoor(X) ∧ appGoal(X)");
  CHECK(core_text("seeDoor(Y) ∧ seeDoor(Z) ∧ seeDoor(W)", *v) == "seeDoor(X)");
  CHECK(core_text("inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z) ∧ awayGoal(Z)", *v) ==
        "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z) ∧ awayGoal(Z)");
  // A variable may fold onto a constant of its type (only in hand-written conjunctions: an
  // abstraction never keeps a constant of an abstracted type).
  CHECK(core_text("seeDoor(d1) ∧ seeDoor(Y)", *v) == "seeDoor(d1)");
  CHECK(core_text("seeDoor(d1) ∧ seeDoor(Y) ∧ appGoal(Y)", *v) ==
        "seeDoor(X) ∧ appGoal(X) ∧ seeDoor(d1)");
  CHECK(core_text("inRoom(r1) ∧ seeDoor(Y)", *v) ==
        "seeDoor(X) ∧ inRoom(r1)");  // ground atoms last
  const auto g = graph_vocabulary();
  // A path retracts onto an edge; a directed cycle is its own core; two cycles of length 3 fold.
  CHECK(core_text("p(A, B) ∧ p(B, C)", *g) == "p(X, Y) ∧ p(Z, X)");  // directed paths do not fold
  CHECK(core_text("p(A, B) ∧ p(C, B)", *g) == "p(X, Y)");
  CHECK(core_text("p(A,B) ∧ p(B,C) ∧ p(C,A) ∧ p(D,E) ∧ p(E,F) ∧ p(F,D)", *g) ==
        core_text("p(A,B) ∧ p(B,C) ∧ p(C,A)", *g));
  // Types are respected: a room variable does not fold onto a door variable.
  CHECK(core_text("appGoal(X:room) ∧ appGoal(Y:door)", *v) ==
        canonical("appGoal(X:room) ∧ appGoal(Y:door)", *v));
  const auto h =
      find_homomorphism(parse_abstract_state("seeDoor(A) ∧ appGoal(A)", *v),
                        parse_abstract_state("seeDoor(B) ∧ seeDoor(C) ∧ appGoal(C)", *v), *v);
  REQUIRE(h);
  CHECK(*h == std::vector<Term>{Term::variable(1)});
  CHECK_FALSE(find_homomorphism(parse_abstract_state("seeDoor(A) ∧ awayGoal(A)", *v),
                                parse_abstract_state("seeDoor(B) ∧ appGoal(B)", *v), *v));
}

TEST_CASE("canonical forms agree with a brute-force variant test", "[abstract_state][canonical]") {
  const auto v = graph_vocabulary();
  std::mt19937_64 gen(11);
  auto random_state = [&](std::uint32_t k, int m) {
    AbstractState s;
    for (int i = 0; i < m; ++i) {
      const rmdp::PredicateId p = static_cast<rmdp::PredicateId>(gen() % 2);
      AbstractAtom a{p, {}};
      for (std::size_t j = 0; j < v->predicate(p).arity(); ++j)
        a.arguments.push_back(Term::variable(static_cast<std::uint32_t>(gen() % k)));
      s.atoms.push_back(a);
    }
    s.variable_types.assign(k, 0);
    return s;
  };
  // Brute force: some bijection of the variables maps the atom set of a onto that of b.
  auto brute = [&](const AbstractState& a, const AbstractState& b) {
    auto atoms = [](const AbstractState& s, const std::vector<std::uint32_t>& perm) {
      std::vector<AbstractAtom> out;
      for (AbstractAtom x : s.atoms) {
        for (auto& t : x.arguments) t.index = perm[t.index];
        out.push_back(x);
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      return out;
    };
    std::vector<std::uint32_t> id(a.num_variables());
    std::iota(id.begin(), id.end(), 0u);
    const auto target = atoms(b, id);
    std::vector<std::uint32_t> perm = id;
    do {
      if (atoms(a, perm) == target) return true;
    } while (std::next_permutation(perm.begin(), perm.end()));
    return false;
  };
  int variants = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::uint32_t k = 3 + static_cast<std::uint32_t>(gen() % 3);
    const int m = 3 + static_cast<int>(gen() % 4);
    AbstractState a = random_state(k, m), b = random_state(k, m);
    // Only structures where every variable occurs (what abstractions produce).
    auto all_used = [&](const AbstractState& s) {
      std::vector<bool> used(k, false);
      for (const auto& x : s.atoms)
        for (const auto& t : x.arguments) used[t.index] = true;
      return std::all_of(used.begin(), used.end(), [](bool u) { return u; });
    };
    if (!all_used(a) || !all_used(b)) continue;
    const bool expected = brute(a, b);
    variants += expected;
    INFO(to_string(a, *v) << "  vs  " << to_string(b, *v));
    CHECK(are_variants(a, b, *v) == expected);
  }
  CHECK(variants > 0);
}
