#include <catch2/catch.hpp>
#include <functional>
#include <memory>
#include <unordered_set>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/state_description.hpp"

using namespace rmdp;
using namespace rmdp::model;

TEST_CASE("a state description is the sorted set of its true atoms", "[state]") {
  const StateDescription a{5, 1, 3, 1};
  CHECK(a.size() == 3);
  CHECK(std::vector<AtomId>(a.atoms().begin(), a.atoms().end()) == std::vector<AtomId>{1, 3, 5});
  CHECK(a.contains(3));
  CHECK_FALSE(a.contains(2));  // closed world: absent atoms are false
  const StateDescription b{3, 5, 1};
  CHECK(a == b);
  CHECK(a.hash() == b.hash());
  CHECK(std::hash<StateDescription>{}(a) == a.hash());
  std::unordered_set<StateDescription> set{a, b, StateDescription{1, 3}};
  CHECK(set.size() == 2);
}

TEST_CASE("a state description prints in the paper's notation", "[state]") {
  auto v = std::make_shared<Vocabulary>();
  const TypeId room = v->add_type("room");
  const TypeId door = v->add_type("door");
  const ConstantId r1 = v->add_constant("r1", room);
  v->add_constant("d1", door);
  const ConstantId d2 = v->add_constant("d2", door);
  const PredicateId in_room = v->add_predicate("inRoom", PredicateKind::state, {room});
  const PredicateId see_door = v->add_predicate("seeDoor", PredicateKind::state, {door});
  const PredicateId near_goal = v->add_predicate("nearGoal", PredicateKind::state, {});
  const HerbrandBase hb(v, PredicateKind::state);
  const StateDescription s{hb.id({see_door, {d2}}), hb.id({in_room, {r1}})};
  CHECK(to_string(s, hb) == "inRoom(r1) ∧ seeDoor(d2)");
  CHECK(to_string(StateDescription{hb.id({near_goal, {}})}, hb) == "nearGoal");
  CHECK(to_string(StateDescription{}, hb) == "⊤");
}

TEST_CASE("a state description beyond its inline atoms copies, moves and compares by its atoms",
          "[state]") {
  const std::vector<rmdp::AtomId> many{9, 3, 7, 1, 8, 2, 6, 5, 12, 11, 10};  // beyond inline
  REQUIRE(many.size() > rmdp::model::StateDescription::inline_capacity);
  const rmdp::model::StateDescription big(many);
  const rmdp::model::StateDescription small{4, 2, 4};
  CHECK(std::vector<rmdp::AtomId>(big.atoms().begin(), big.atoms().end()) ==
        std::vector<rmdp::AtomId>{1, 2, 3, 5, 6, 7, 8, 9, 10, 11, 12});
  CHECK(small.size() == 2);
  CHECK(big.heap_bytes() == many.size() * sizeof(rmdp::AtomId));
  CHECK(small.heap_bytes() == 0);

  rmdp::model::StateDescription copy = big;
  CHECK(copy == big);
  CHECK(copy.atoms().data() != big.atoms().data());  // its own storage
  rmdp::model::StateDescription moved = std::move(copy);
  CHECK(moved == big);
  copy = small;  // a moved-from description can be assigned again
  CHECK(copy == small);
  copy = big;
  CHECK(copy == big);
  copy = small;
  CHECK(copy == small);
  moved = std::move(copy);
  CHECK(moved == small);
  CHECK(moved.contains(4));
  CHECK_FALSE(moved.contains(3));

  // Duplicates beyond the inline size that leave few atoms, and the order of descriptions.
  const rmdp::model::StateDescription dup(
      std::vector<rmdp::AtomId>{5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 1});
  CHECK(dup == rmdp::model::StateDescription({1, 5}));
  CHECK(rmdp::model::StateDescription({1, 2}) < rmdp::model::StateDescription({1, 3}));
  CHECK(rmdp::model::StateDescription({1, 2}) < big);  // {1, 2} is a prefix of big's atoms
  CHECK_FALSE(big < rmdp::model::StateDescription({1, 2}));
  CHECK(std::hash<rmdp::model::StateDescription>{}(big) ==
        std::hash<rmdp::model::StateDescription>{}(rmdp::model::StateDescription(many)));
}
