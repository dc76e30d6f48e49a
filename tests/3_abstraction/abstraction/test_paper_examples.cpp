// Examples 1, 2 and 3 of the paper (Sections 2 and 3) and sigma_1, sigma_2 of Section 5.1.

#include <catch2/catch.hpp>

#include "models.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/groundings.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;

namespace {

/// Example 1's vocabulary: P_S = {p1/1, p2/1, p3/1}, C = {a, b}; one action noop.
std::shared_ptr<model::Vocabulary> example1_vocabulary() {
  auto v = std::make_shared<model::Vocabulary>();
  const auto t = v->add_type("object");
  v->add_constant("a", t);
  v->add_constant("b", t);
  for (const char* p : {"p1", "p2", "p3"}) v->add_predicate(p, model::PredicateKind::state, {t});
  v->add_predicate("noop", model::PredicateKind::action, {});
  return v;
}

/// Every complete truth assignment over HB (no constraints in B): 2^6 = 64 states.
model::TabularRmdp all_assignments(const test::Bases& b) {
  model::TabularRmdpBuilder builder(b.states, b.actions);
  const auto noop = builder.add_action(b.action("noop"));
  for (std::uint32_t mask = 0; mask < (1u << b.states->size()); ++mask) {
    std::vector<rmdp::AtomId> atoms;
    for (rmdp::AtomId i = 0; i < b.states->size(); ++i)
      if (mask & (1u << i)) atoms.push_back(i);
    const auto s = builder.add_state(model::StateDescription(atoms));
    builder.add_transition(s, noop, s, 1.0);
  }
  std::vector<rmdp::StateId> all(builder.num_states());
  std::iota(all.begin(), all.end(), 0u);
  builder.set_initial_uniform(all);
  return builder.build();
}

std::vector<std::string> names(const std::vector<rmdp::StateId>& states,
                               const model::TabularRmdp& m) {
  std::vector<std::string> out;
  for (const auto s : states) out.push_back(m.state_name(s));
  return out;
}

}  // namespace

TEST_CASE("Example 1: p1(a) ∧ p2(b) denotes one complete truth assignment (closed world)",
          "[paper]") {
  const test::Bases b(example1_vocabulary());
  const AbstractState s1 = parse_abstract_state("p1(a) ∧ p2(b)", *b.vocabulary);
  CHECK(dnf(s1, *b.states, Substitution::plain) ==
        "(p1(a) ∧ ¬p2(a) ∧ ¬p3(a) ∧ ¬p1(b) ∧ p2(b) ∧ ¬p3(b))");
}

TEST_CASE("Example 1 / Section 3: p1(X) grounds to exactly the two states of the DNF", "[paper]") {
  const test::Bases b(example1_vocabulary());
  const AbstractState sigma = parse_abstract_state("p1(X)", *b.vocabulary);
  // The DNF printed in Section 3, literal for literal.
  const std::string paper =
      "(p1(a) ∧ ¬p2(a) ∧ ¬p3(a) ∧ ¬p1(b) ∧ ¬p2(b) ∧ ¬p3(b)) ∨ "
      "(¬p1(a) ∧ ¬p2(a) ∧ ¬p3(a) ∧ p1(b) ∧ ¬p2(b) ∧ ¬p3(b))";
  for (const Substitution sub : {Substitution::plain, Substitution::injective}) {
    CHECK(dnf(sigma, *b.states, sub) == paper);
    const auto grounded = ground_descriptions(sigma, *b.states, sub);
    REQUIRE(grounded.size() == 2);
    CHECK(model::to_string(grounded[0], *b.states) == "p1(a)");
    CHECK(model::to_string(grounded[1], *b.states) == "p1(b)");
  }
  // Over the 64 states satisfying the (empty) knowledge base, S_sigma is exactly those two.
  const model::TabularRmdp m = all_assignments(b);
  REQUIRE(m.num_states() == 64);
  const Abstraction abs(m);
  CHECK(names(ground_states(abs, sigma, Substitution::plain), m) ==
        std::vector<std::string>{"p1(a)", "p1(b)"});
  CHECK(names(ground_states(abs, sigma, Substitution::injective), m) ==
        std::vector<std::string>{"p1(a)", "p1(b)"});
  // And the abstraction map agrees: the sigma named p1(X) holds those two states.
  const auto id = abs.find_state("p1(X)");
  REQUIRE(id);
  CHECK(names({abs.members(*id).begin(), abs.members(*id).end()}, m) ==
        std::vector<std::string>{"p1(a)", "p1(b)"});
  // p1(X) ∧ p1(Y) is another abstract state (the state with both atoms).
  CHECK(names(ground_states(abs, parse_abstract_state("p1(X) ∧ p1(Y)", *b.vocabulary),
                            Substitution::injective),
              m) == std::vector<std::string>{"p1(a) ∧ p1(b)"});
}

TEST_CASE("Example 1: the 64 states partition under injective substitution, not under plain",
          "[paper][verification]") {
  const test::Bases b(example1_vocabulary());
  const model::TabularRmdp m = all_assignments(b);
  AbstractionSettings settings;
  settings.substitution = Substitution::injective;
  const Abstraction injective(m, {}, settings);
  const PartitionReport ok = verify_partition(injective);
  CHECK(ok.is_partition());
  CHECK(ok.counterexample.empty());
  settings.substitution = Substitution::plain;
  const Abstraction plain(m, {}, settings);
  CHECK(plain.state_map().size() == injective.state_map().size());
  const PartitionReport bad = verify_partition(plain);
  CHECK_FALSE(bad.is_partition());
  const PartitionReport structural = verify_partition(plain, {VerifyMethod::structural});
  CHECK(structural.members == bad.members);
  CHECK(structural.counterexample == bad.counterexample);
  CHECK(verify_partition(injective, {VerifyMethod::structural}).members == ok.members);
  CHECK(bad.covers());
  CHECK_FALSE(bad.disjoint());
  // The smallest overlap: p1(a) is also p1(X) ∧ p1(Y) with X = Y = a.
  INFO(bad.counterexample);
  CHECK(bad.counterexample.find("`p1(a)`") != std::string::npos);
  CHECK(bad.counterexample.find("`p1(X) ∧ p1(Y)` by {X/a, Y/a}") != std::string::npos);
  CHECK(bad.counterexample.find("`p1(X)` by {X/a}") != std::string::npos);
}

TEST_CASE("Example 2: inRoom(a) and inRoom(b) are abstracted by inRoom(X)", "[paper]") {
  auto v = std::make_shared<model::Vocabulary>();
  const auto room = v->add_type("room");
  v->add_constant("a", room);
  v->add_constant("b", room);
  v->add_predicate("inRoom", model::PredicateKind::state, {room});
  v->add_predicate("stay", model::PredicateKind::action, {});
  const test::Bases b(v);
  const model::TabularRmdp m =
      test::make_listed(b, {{"inRoom(a)", {"stay"}}, {"inRoom(b)", {"stay"}}}, {"stay"});
  const Abstraction abs(m);
  REQUIRE(abs.num_abstract_states() == 1);
  CHECK(abs.state_name(0) == "inRoom(X)");
  CHECK(abs.members(0).size() == 2);
  CHECK(verify_partition(abs).is_partition());
}

TEST_CASE("Example 3: sigma = {p1(X1), p2(X2, X3)} abstracts s1 and s2", "[paper]") {
  auto v = std::make_shared<model::Vocabulary>();
  const auto t = v->add_type("t");
  for (const char* c : {"t1", "t2", "t3", "t4"}) v->add_constant(c, t);
  v->add_predicate("p1", model::PredicateKind::state, {t});
  v->add_predicate("p2", model::PredicateKind::state, {t, t});
  v->add_predicate("noop", model::PredicateKind::action, {});
  const test::Bases b(v);
  const model::TabularRmdp m = test::make_listed(
      b, {{"p1(t1) ∧ p2(t1, t2)", {"noop"}}, {"p1(t3) ∧ p2(t3, t4)", {"noop"}}}, {"noop"});
  const AbstractState sigma = parse_abstract_state("p1(X1) ∧ p2(X2, X3)", *v);
  CHECK(to_string(canonical_form(sigma, *v), *v) == "p1(X) ∧ p2(Y, Z)");
  // P_sigma = {p1/1, p2/2}; s1 by {X1/t1, X2/t1, X3/t2}: two variables take one constant, which
  // the paper's (plain) substitution allows.
  const Abstraction abs(m);
  CHECK(ground_states(abs, sigma, Substitution::plain) == std::vector<rmdp::StateId>{0, 1});
  // Under object identity X1 and X2 must differ: s1 and s2 are not groundings of sigma.
  CHECK(ground_states(abs, sigma, Substitution::injective).empty());
  // The abstraction map gives both states the abstract state that links X1 and X2.
  REQUIRE(abs.num_abstract_states() == 1);
  CHECK(abs.state_name(0) == "p1(X) ∧ p2(X, Y)");
  CHECK(ground_states(abs, abs.state(0), Substitution::injective) ==
        std::vector<rmdp::StateId>{0, 1});
}

TEST_CASE("Section 5.1: sigma_1 and sigma_2 of the navigation task", "[paper]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  CHECK(abs.state_name(abs.sigma_of(0)) == "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal");
  CHECK(abs.state_name(abs.sigma_of(1)) == "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
  CHECK(abs.members(abs.sigma_of(1)).size() == 2);  // states 1 and 9
  CHECK(abs.state_name(abs.sigma_of(2)) ==
        "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z) ∧ awayGoal(Z)");
  CHECK(abs.sigma_of(2) == abs.sigma_of(3));
  CHECK(abs.state_name(abs.sigma_of(4)) == "inRoom(X) ∧ nearGoal");
  CHECK(abs.action_name(abs.alpha_of(0)) == "goToDoorAppGoal(X)");
  CHECK(abs.action_name(abs.alpha_of(6)) == "goToEmptyAppGoal");
}
