#include <catch2/catch.hpp>
#include <memory>
#include <set>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

using namespace rmdp;
using namespace rmdp::model;

namespace {

// The navigation flavour of Section 5.1: objects with subtypes.
struct Fixture {
  std::shared_ptr<Vocabulary> v = std::make_shared<Vocabulary>();
  TypeId object = v->add_type("object");
  TypeId room = v->add_type("room", object);
  TypeId door = v->add_type("door", object);
  ConstantId r1 = v->add_constant("r1", room);
  ConstantId d1 = v->add_constant("d1", door);
  ConstantId r2 = v->add_constant("r2", room);
  ConstantId d2 = v->add_constant("d2", door);
  PredicateId in_room = v->add_predicate("inRoom", PredicateKind::state, {room});
  PredicateId near_goal = v->add_predicate("nearGoal", PredicateKind::state, {});
  PredicateId app_goal = v->add_predicate("appGoal", PredicateKind::state, {object});
  PredicateId connects = v->add_predicate("connects", PredicateKind::state, {door, room});
  PredicateId go_to_door = v->add_predicate("goToDoorAppGoal", PredicateKind::action, {door});
};

}  // namespace

TEST_CASE("types, constants and predicates are interned to dense ids", "[vocabulary]") {
  Fixture f;
  CHECK(f.v->num_types() == 3);
  CHECK(f.v->num_constants() == 4);
  CHECK(f.v->num_predicates() == 5);
  CHECK(f.v->find_type("door") == f.door);
  CHECK(f.v->find_constant("r2") == f.r2);
  CHECK(f.v->find_predicate("nearGoal") == f.near_goal);
  CHECK_FALSE(f.v->find_constant("r3"));
  CHECK(f.v->predicate(f.connects).arity() == 2);
}

TEST_CASE("a type's domain holds its subtypes' constants in id order", "[vocabulary]") {
  Fixture f;
  auto objects = f.v->constants_of(f.object);
  CHECK(std::vector<ConstantId>(objects.begin(), objects.end()) ==
        std::vector<ConstantId>{f.r1, f.d1, f.r2, f.d2});
  auto rooms = f.v->constants_of(f.room);
  CHECK(std::vector<ConstantId>(rooms.begin(), rooms.end()) == std::vector<ConstantId>{f.r1, f.r2});
  CHECK(f.v->is_subtype(f.room, f.object));
  CHECK_FALSE(f.v->is_subtype(f.object, f.room));
  CHECK(f.v->position_in(f.room, f.r2) == 1);
  CHECK_FALSE(f.v->position_in(f.room, f.d1));
}

TEST_CASE("duplicate names and unknown ids are rejected", "[vocabulary]") {
  Fixture f;
  CHECK_THROWS_WITH(f.v->add_type("room"), "duplicate type 'room'");
  CHECK_THROWS_WITH(f.v->add_constant("r1", f.room), "duplicate constant 'r1'");
  CHECK_THROWS_WITH(f.v->add_predicate("inRoom", PredicateKind::state, {f.room}),
                    "duplicate predicate 'inRoom'");
  CHECK_THROWS_AS(f.v->add_constant("x", 99), VocabularyError);
  CHECK_THROWS_AS(f.v->add_type("t", 99), VocabularyError);
}

TEST_CASE("atoms are checked for arity and argument types", "[vocabulary]") {
  Fixture f;
  CHECK_NOTHROW(f.v->check_atom({f.app_goal, {f.d1}}));
  CHECK_THROWS_WITH(f.v->check_atom({f.in_room, {f.d1}}),
                    "argument 1 of 'inRoom' must be of type 'room', but 'd1' is of type 'door'");
  CHECK_THROWS_WITH(f.v->check_atom({f.in_room, {}}),
                    "predicate 'inRoom' has arity 1, given 0 arguments");
  CHECK(f.v->to_string({f.connects, {f.d2, f.r1}}) == "connects(d2,r1)");
  CHECK(f.v->to_string({f.near_goal, {}}) == "nearGoal");
}

TEST_CASE("the Herbrand base numbers every well-typed ground atom once", "[herbrand]") {
  Fixture f;
  HerbrandBase states(f.v, PredicateKind::state);
  // inRoom: 2 rooms, nearGoal: 1, appGoal: 4 objects, connects: 2 doors x 2 rooms.
  REQUIRE(states.size() == 2 + 1 + 4 + 4);
  std::set<Atom> seen;
  for (AtomId id = 0; id < states.size(); ++id) {
    const Atom a = states.atom(id);
    CHECK(states.id(a) == id);
    CHECK(states.predicate_of(id) == a.predicate);
    CHECK_NOTHROW(f.v->check_atom(a));
    seen.insert(a);
  }
  CHECK(seen.size() == states.size());
  CHECK(states.to_string(states.id({f.connects, {f.d2, f.r2}})) == "connects(d2,r2)");
  CHECK_THROWS_AS(states.id({f.go_to_door, {f.d1}}), VocabularyError);
  CHECK_THROWS_AS(states.atom(static_cast<AtomId>(states.size())), std::out_of_range);

  HerbrandBase actions(f.v, PredicateKind::action);
  CHECK(actions.size() == 2);
  CHECK(actions.to_string(0) == "goToDoorAppGoal(d1)");
}
