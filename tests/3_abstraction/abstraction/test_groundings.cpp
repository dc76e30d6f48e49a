#include <catch2/catch.hpp>

#include "models.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/groundings.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;

TEST_CASE("ground_states of arbitrary conjunctions, closed world over the described predicates",
          "[groundings]") {
  const test::Navigation nav;
  const model::Vocabulary& v = *nav.bases.vocabulary;
  const Abstraction abs(nav.model);
  auto states = [&](const std::string& text, Substitution s) {
    return ground_states(abs, parse_abstract_state(text, v), s);
  };
  CHECK(states("inRoom(X) ∧ nearGoal", Substitution::plain) == std::vector<rmdp::StateId>{4});
  CHECK(states("inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z)", Substitution::plain) ==
        std::vector<rmdp::StateId>{7, 8});
  CHECK(states("inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z)", Substitution::injective) ==
        std::vector<rmdp::StateId>{8});
  CHECK(states("inCorridor(c1) ∧ seeDoor(d1)", Substitution::plain) ==
        std::vector<rmdp::StateId>{7});
  CHECK(states("seeDoor(X)", Substitution::plain).empty());  // closed world: every state has more
  // With nearGoal left out, it is unconstrained: inRoom(X) matches state 4 (inRoom(r2) ∧ nearGoal).
  AbstractionSettings left;
  left.left_out_predicates = {"nearGoal"};
  const Abstraction l(nav.model, {}, left);
  CHECK(ground_states(l, parse_abstract_state("inRoom(X)", v), Substitution::plain) ==
        std::vector<rmdp::StateId>{4});
}

TEST_CASE("ground_descriptions and dnf", "[groundings]") {
  const test::Navigation nav;
  const model::Vocabulary& v = *nav.bases.vocabulary;
  const auto sigma = parse_abstract_state("seeDoor(X) ∧ seeDoor(Y)", v);
  CHECK(ground_descriptions(sigma, *nav.bases.states, Substitution::plain).size() ==
        6);  // 3 singletons + 3 pairs
  CHECK(ground_descriptions(sigma, *nav.bases.states, Substitution::injective).size() == 3);
  // Variables range over constants of exactly their type: no constant is just an `object`.
  CHECK(dnf(parse_abstract_state("inRoom(X) ∧ appGoal(Y)", v), *nav.bases.states,
            Substitution::plain) == "⊥");
  CHECK_THROWS_AS(ground_descriptions(sigma, *nav.bases.states, Substitution::plain, 5),
                  AbstractionError);
}
