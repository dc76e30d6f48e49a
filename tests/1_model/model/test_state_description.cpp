#include <catch2/catch.hpp>
#include <memory>
#include <unordered_set>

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
