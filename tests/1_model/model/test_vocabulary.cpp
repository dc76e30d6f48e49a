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

namespace {

std::vector<ConstantId> members(const Vocabulary& v, TypeId t) {
  auto m = v.constants_of(t);
  return {m.begin(), m.end()};
}

}  // namespace

TEST_CASE("a type with several supertypes belongs to each, its constants once", "[vocabulary]") {
  // A diamond: sub < cell, level; cell < place; level < place.
  Vocabulary v;
  const TypeId place = v.add_type("place");
  const TypeId cell = v.add_type("cell", place);
  const TypeId level = v.add_type("level", place);
  const TypeId sub = v.add_type("sub", cell);
  v.add_supertype(sub, level);
  const ConstantId c1 = v.add_constant("c1", cell);
  const ConstantId s1 = v.add_constant("s1", sub);
  const ConstantId l1 = v.add_constant("l1", level);
  const ConstantId s2 = v.add_constant("s2", sub);
  CHECK(v.type(sub).supertypes == std::vector<TypeId>{cell, level});
  CHECK(members(v, place) == std::vector<ConstantId>{c1, s1, l1, s2});  // each once, id order
  CHECK(members(v, cell) == std::vector<ConstantId>{c1, s1, s2});
  CHECK(members(v, level) == std::vector<ConstantId>{s1, l1, s2});
  CHECK(members(v, sub) == std::vector<ConstantId>{s1, s2});
  CHECK(v.is_subtype(sub, level));
  CHECK(v.is_subtype(sub, place));
  CHECK_FALSE(v.is_subtype(cell, level));
  CHECK(std::vector<TypeId>(v.ancestors(sub).begin(), v.ancestors(sub).end()) ==
        std::vector<TypeId>{place, cell, level, sub});
  CHECK(v.position_in(level, l1) == 1);
  const PredicateId at = v.add_predicate("at", PredicateKind::state, {level});
  CHECK_NOTHROW(v.check_atom({at, {s2}}));
  CHECK_THROWS_WITH(v.check_atom({at, {c1}}),
                    "argument 1 of 'at' must be of type 'level', but 'c1' is of type 'cell'");
}

TEST_CASE("a supertype added after the constants gives the order of one built at once",
          "[vocabulary]") {
  // A union type made after its members (PPDDL's `either`): same domains as declared upfront.
  Vocabulary late;
  const TypeId a = late.add_type("a");
  const TypeId b = late.add_type("b");
  late.add_constant("a1", a);
  late.add_constant("b1", b);
  late.add_constant("a2", a);
  const TypeId sub = late.add_type("sub", a);
  late.add_constant("s1", sub);
  const TypeId either = late.add_type("either_a_b");
  late.add_supertype(b, either);
  late.add_supertype(a, either);
  late.add_supertype(a, either);  // given twice, kept once
  CHECK(late.type(a).supertypes == std::vector<TypeId>{either});
  CHECK(members(late, either) == std::vector<ConstantId>{0, 1, 2, 3});
  CHECK(late.is_subtype(sub, either));  // through a
  late.add_constant("b2", b);
  CHECK(members(late, either) == std::vector<ConstantId>{0, 1, 2, 3, 4});
}

TEST_CASE("a supertype that would close a cycle is rejected", "[vocabulary]") {
  Vocabulary v;
  const TypeId top = v.add_type("top");
  const TypeId mid = v.add_type("mid", top);
  const TypeId low = v.add_type("low", mid);
  const TypeId other = v.add_type("other");
  CHECK_THROWS_WITH(v.add_supertype(top, low),
                    "making 'low' a supertype of 'top' would form a cycle");
  CHECK_THROWS_AS(v.add_supertype(mid, mid), VocabularyError);
  CHECK_THROWS_AS(v.add_supertype(mid, 99), VocabularyError);
  v.add_supertype(other, top);  // not a cycle: other was a root
  CHECK(v.is_subtype(other, top));
  CHECK_FALSE(v.is_subtype(low, other));
  CHECK(v.type(top).supertypes.empty());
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
