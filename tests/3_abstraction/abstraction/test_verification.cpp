#include <catch2/catch.hpp>

#include "models.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/groundings.hpp"
#include "rmdp/3_abstraction/abstraction/numbering.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
using Catch::Matchers::Contains;

namespace {

Abstraction make(const model::TabularRmdp& m, Semantics semantics, Substitution substitution,
                 std::vector<bool> observed = {}) {
  AbstractionSettings s;
  s.semantics = semantics;
  s.substitution = substitution;
  return Abstraction(m, observed, s);
}

}  // namespace

TEST_CASE("injective substitution: the navigation abstraction is a partition", "[verification]") {
  const test::Navigation nav;
  const Abstraction abs = make(nav.model, Semantics::variant, Substitution::injective);
  const PartitionReport r = verify_partition(abs);
  INFO(describe(r, abs));
  CHECK(r.is_partition());
  CHECK(r.counterexample.empty());
  CHECK(r.substitutions > 0);
  CHECK(r.groundings_outside > 0);  // e.g. inRoom(r1) ∧ nearGoal is not a state of this task
  for (AbstractStateId s = 0; s < abs.num_abstract_states(); ++s) {
    const auto m = abs.members(s);
    CHECK(r.members[s] == std::vector<rmdp::StateId>(m.begin(), m.end()));
  }
  CHECK_THAT(describe(r, abs), Contains("partition: yes"));
}

TEST_CASE(
    "plain substitution: two atoms of one predicate make overlaps, and the verifier prints them",
    "[verification]") {
  const test::Navigation nav;
  const Abstraction abs = make(nav.model, Semantics::variant, Substitution::plain);
  const PartitionReport r = verify_partition(abs);
  CHECK_FALSE(r.is_partition());
  CHECK(r.covers());
  CHECK(r.non_empty());
  CHECK(r.agrees_with_map());
  REQUIRE_FALSE(r.overlaps.empty());
  // inCorridor(c1) ∧ seeDoor(d1) (state 7) is also inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z) with
  // Y = Z = d1, and inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z) ∧ seeDoor(W) with Y = Z = W = d1.
  const auto seven = std::find_if(r.overlaps.begin(), r.overlaps.end(),
                                  [](const Overlap& o) { return o.state == 7; });
  REQUIRE(seven != r.overlaps.end());
  CHECK(seven->sigmas.size() == 3);
  const std::string text = describe(r, abs);
  INFO(text);
  CHECK_THAT(text, Contains("partition: NO"));
  CHECK_THAT(r.counterexample,
             Contains("state 7 `inCorridor(c1) ∧ seeDoor(d1)` is in 3 abstract states"));
  CHECK_THAT(r.counterexample,
             Contains("`inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z)` by {X/c1, Y/d1, Z/d1}"));
  CHECK_THAT(r.counterexample, Contains("`inCorridor(X) ∧ seeDoor(Y)` by {X/c1, Y/d1}"));
  // Each σ by the number users see everywhere (id + 1), with its own name.
  for (const AbstractStateId sigma : seven->sigmas)
    CHECK_THAT(r.counterexample, Contains("\n  σ" + std::to_string(sigma + 1) + " = `" +
                                          abs.state_name(sigma) + "`"));
  CHECK_THAT(r.counterexample, Contains("(the abstraction map puts it in σ" +
                                        std::to_string(abs.sigma_of(7) + 1) + ")"));
}

TEST_CASE("abstract states and actions are numbered from 1 for users", "[verification]") {
  CHECK(display_number(0) == 1);
  CHECK(display_number(13) == 14);
  CHECK(sigma_label(0) == "σ1");
  CHECK(sigma_label(4) == "σ5");
  CHECK(alpha_label(2) == "α3");
}

TEST_CASE("the structural method and matching give the S_sigma of the enumeration",
          "[verification]") {
  const test::Navigation nav;
  for (const Substitution sub : {Substitution::plain, Substitution::injective}) {
    const Abstraction abs = make(nav.model, Semantics::variant, sub);
    const PartitionReport enumerated = verify_partition(abs, {VerifyMethod::enumerate});
    const PartitionReport structural = verify_partition(abs, {VerifyMethod::structural});
    const PartitionReport matched = verify_partition(abs, {VerifyMethod::structural, 0, 0});
    CHECK(enumerated.method == VerifyMethod::enumerate);
    CHECK(structural.method == VerifyMethod::structural);
    CHECK(structural.matched_sigmas == 0);
    CHECK(matched.matched_sigmas == (sub == Substitution::plain ? abs.num_abstract_states() : 0));
    CHECK(structural.members == enumerated.members);
    CHECK(matched.members == enumerated.members);
    CHECK(structural.counterexample == enumerated.counterexample);
    CHECK(structural.is_partition() == (sub == Substitution::injective));
    CHECK(std::string(to_string(structural.method)) == "structural");
  }
}

TEST_CASE("core semantics: S_sigma by theta-equivalence is a partition", "[verification][core]") {
  const test::Navigation nav;
  for (const Substitution sub : {Substitution::plain, Substitution::injective}) {
    const Abstraction abs = make(nav.model, Semantics::core, sub);
    const PartitionReport r = verify_partition(abs);
    INFO(describe(r, abs));
    CHECK(r.is_partition());
    const auto id = abs.find_state("inCorridor(X) ∧ seeDoor(Y)");
    REQUIRE(id);
    CHECK(r.members[*id] == std::vector<rmdp::StateId>{7, 8, 10});
  }
}

TEST_CASE("an unobserved predicate is unconstrained: the abstraction is still a partition",
          "[verification]") {
  const test::Navigation nav;
  const model::Vocabulary& v = *nav.bases.vocabulary;
  CHECK(verify_partition(make(nav.model, Semantics::variant, Substitution::injective,
                              [&] {
                                std::vector<bool> o(v.num_predicates(), true);
                                o[*v.find_predicate("awayGoal")] = false;
                                return o;
                              }()))
            .is_partition());
}

TEST_CASE("random models: enumeration, structural method and per-sigma grounding agree",
          "[verification][random]") {
  const test::Bases b(test::random_navigation_vocabulary(2, 4));
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const model::TabularRmdp m = test::random_navigation(b, 250, seed, 4);
    for (const Substitution sub : {Substitution::plain, Substitution::injective}) {
      const Abstraction abs = make(m, Semantics::variant, sub);
      const PartitionReport e = verify_partition(abs, {VerifyMethod::enumerate});
      const PartitionReport st = verify_partition(abs, {VerifyMethod::structural});
      INFO("seed " << seed << ", " << to_string(sub) << "\n" << describe(st, abs));
      CHECK(st.members == e.members);
      CHECK(st.counterexample == e.counterexample);
      CHECK(e.is_partition() == (sub == Substitution::injective));
      for (AbstractStateId sigma = 0; sigma < abs.num_abstract_states(); sigma += 7)
        CHECK(ground_states(abs, abs.state(sigma), sub) == e.members[sigma]);
    }
    const Abstraction core = make(m, Semantics::core, Substitution::plain);
    const PartitionReport c = verify_partition(core);
    INFO(describe(c, core));
    CHECK(c.is_partition());
    CHECK(c.method == VerifyMethod::structural);
    for (AbstractStateId sigma = 0; sigma < core.num_abstract_states(); ++sigma)
      CHECK(ground_states(core, core.state(sigma), Substitution::plain) == c.members[sigma]);
  }
}
