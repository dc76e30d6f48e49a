#pragma once
// Hand-made relational models for the abstraction tests, written in the paper's notation.

#include <algorithm>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/state_description.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"

namespace rmdp::test {

/// A vocabulary with its two Herbrand bases.
struct Bases {
  std::shared_ptr<model::Vocabulary> vocabulary;
  std::shared_ptr<model::HerbrandBase> states, actions;

  explicit Bases(std::shared_ptr<model::Vocabulary> v)
      : vocabulary(std::move(v)),
        states(std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state)),
        actions(std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action)) {}

  /// `inRoom(r1) ∧ seeDoor(d2)` (or `⊤`) as a ground description.
  model::StateDescription state(const std::string& text) const {
    const abstraction::AbstractState s = abstraction::parse_abstract_state(text, *vocabulary);
    std::vector<rmdp::AtomId> ids;
    for (const auto& a : s.atoms) {
      model::Atom atom{a.predicate, {}};
      for (const auto& t : a.arguments) atom.arguments.push_back(t.index);
      ids.push_back(states->id(atom));
    }
    return model::StateDescription(ids);
  }
  /// `goToDoorAppGoal(d1)` as an action atom id.
  rmdp::AtomId action(const std::string& text) const {
    const abstraction::AbstractAction a = abstraction::parse_abstract_action(text, *vocabulary);
    model::Atom atom{a.predicate, {}};
    for (const auto& t : a.arguments) atom.arguments.push_back(t.index);
    return actions->id(atom);
  }
};

/// A model whose states are listed as text, each with a list of allowed actions; every action of
/// a state leads to `next` (or stays when next < 0). Goal states have no action. b0 uniform over
/// the non-goal states.
struct ListedState {
  std::string description;
  std::vector<std::string> actions;
  int next = -1;
  bool goal = false;
};

inline model::TabularRmdp make_listed(const Bases& b, const std::vector<ListedState>& states,
                                      const std::vector<std::string>& actions) {
  model::TabularRmdpBuilder builder(b.states, b.actions);
  for (const ListedState& s : states)
    builder.add_state(b.state(s.description), s.goal ? 1.0 : 0.0, s.goal);
  std::vector<rmdp::AtomId> action_atoms;
  for (const std::string& a : actions) {
    action_atoms.push_back(b.action(a));
    builder.add_action(action_atoms.back());
  }
  std::vector<rmdp::StateId> initial;
  for (rmdp::StateId s = 0; s < states.size(); ++s) {
    if (states[s].goal) continue;
    initial.push_back(s);
    for (const std::string& a : states[s].actions) {
      rmdp::ActionId id = 0;
      while (actions[id] != a) ++id;
      builder.add_transition(
          s, id, states[s].next < 0 ? s : static_cast<rmdp::StateId>(states[s].next), 1.0);
    }
  }
  builder.set_initial_uniform(initial);
  builder.set_horizon(50);
  return builder.build();
}

/// The robot navigation vocabulary of Section 5.1 (a fragment), declared in `order` 0 or 1: the
/// second declares types, constants and predicates in reverse, to check that nothing depends on
/// ids.
inline std::shared_ptr<model::Vocabulary> navigation_vocabulary(int order = 0) {
  auto v = std::make_shared<model::Vocabulary>();
  const rmdp::TypeId object = v->add_type("object");
  std::vector<std::pair<std::string, rmdp::TypeId>> types;
  const char* type_names[] = {"room", "door", "corridor"};
  std::vector<rmdp::TypeId> ids(3);
  for (int k = 0; k < 3; ++k) {
    const int i = order == 0 ? k : 2 - k;
    ids[i] = v->add_type(type_names[i], object);
  }
  const rmdp::TypeId room = ids[0], door = ids[1], corridor = ids[2];
  std::vector<std::pair<std::string, rmdp::TypeId>> constants = {
      {"r1", room}, {"r2", room}, {"d1", door}, {"d2", door}, {"d3", door}, {"c1", corridor}};
  if (order) std::reverse(constants.begin(), constants.end());
  for (const auto& [name, type] : constants) v->add_constant(name, type);
  struct P {
    const char* name;
    model::PredicateKind kind;
    std::vector<rmdp::TypeId> args;
  };
  std::vector<P> predicates = {{"inRoom", model::PredicateKind::state, {room}},
                               {"inCorridor", model::PredicateKind::state, {corridor}},
                               {"seeDoor", model::PredicateKind::state, {door}},
                               {"nearGoal", model::PredicateKind::state, {}},
                               {"appGoal", model::PredicateKind::state, {object}},
                               {"awayGoal", model::PredicateKind::state, {object}},
                               {"goToDoorAppGoal", model::PredicateKind::action, {door}},
                               {"goToDoorAwayGoal", model::PredicateKind::action, {door}},
                               {"goToEmptyAppGoal", model::PredicateKind::action, {}}};
  if (order) std::reverse(predicates.begin(), predicates.end());
  for (const P& p : predicates) v->add_predicate(p.name, p.kind, p.args);
  return v;
}

inline const std::vector<std::string>& navigation_actions() {
  static const std::vector<std::string> a = {
      "goToDoorAppGoal(d1)",  "goToDoorAppGoal(d2)",  "goToDoorAppGoal(d3)", "goToDoorAwayGoal(d1)",
      "goToDoorAwayGoal(d2)", "goToDoorAwayGoal(d3)", "goToEmptyAppGoal"};
  return a;
}

/// Eleven states of a navigation task; state 4 is the goal.
inline const std::vector<ListedState>& navigation_states() {
  static const std::vector<ListedState> s = {
      /* 0 */ {"inRoom(r2) ∧ seeDoor(d1) ∧ appGoal(d1) ∧ nearGoal",
               {"goToDoorAppGoal(d1)", "goToEmptyAppGoal"},
               4},
      /* 1 */ {"inRoom(r1) ∧ seeDoor(d2) ∧ appGoal(d2)", {"goToDoorAppGoal(d2)"}, 6},
      /* 2 */
      {"inRoom(r1) ∧ seeDoor(d1) ∧ seeDoor(d2) ∧ appGoal(d1) ∧ awayGoal(d2)",
       {"goToDoorAppGoal(d1)", "goToDoorAwayGoal(d2)"},
       0},
      /* 3 */
      {"inRoom(r1) ∧ seeDoor(d2) ∧ seeDoor(d3) ∧ appGoal(d2) ∧ awayGoal(d3)",
       {"goToDoorAppGoal(d2)", "goToDoorAwayGoal(d3)"},
       0},
      /* 4 */ {"inRoom(r2) ∧ nearGoal", {}, -1, true},
      /* 5 */
      {"inCorridor(c1) ∧ seeDoor(d1) ∧ seeDoor(d3) ∧ appGoal(d1)",
       {"goToDoorAppGoal(d1)", "goToDoorAwayGoal(d3)"},
       0},
      /* 6 */ {"inCorridor(c1) ∧ seeDoor(d3) ∧ appGoal(d3)", {"goToDoorAppGoal(d3)"}, 2},
      /* 7 */ {"inCorridor(c1) ∧ seeDoor(d1)", {"goToDoorAwayGoal(d1)"}, 6},
      /* 8 */
      {"inCorridor(c1) ∧ seeDoor(d1) ∧ seeDoor(d2)",
       {"goToDoorAwayGoal(d1)", "goToDoorAwayGoal(d2)"},
       7},
      /* 9 */ {"inRoom(r2) ∧ seeDoor(d3) ∧ appGoal(d3)", {"goToEmptyAppGoal"}, 1},
      /* 10 */
      {"inCorridor(c1) ∧ seeDoor(d1) ∧ seeDoor(d2) ∧ seeDoor(d3)",
       {"goToDoorAwayGoal(d1)", "goToDoorAwayGoal(d2)", "goToDoorAwayGoal(d3)"},
       8},
  };
  return s;
}

struct Navigation {
  Bases bases;
  model::TabularRmdp model;
  explicit Navigation(int order = 0)
      : bases(navigation_vocabulary(order)),
        model(make_listed(bases, navigation_states(), navigation_actions())) {}
};

/// n distinct random states over rooms r1..r{rooms}, doors d1..d{doors}: inRoom, seen doors each
/// approaching or moving away from the goal, a binary `between` relation among seen doors,
/// nearGoal. Every state has one self-loop action. For cross-checks of the verification methods.
/// `door_actions`: the states also allow (as self-loops) goTo(d) for each seen door and one random
/// door, and pass(d, e) for some ordered pairs of seen and random doors, so that linked abstract
/// actions meet seen, unseen, symmetric and repeated doors.
inline model::TabularRmdp random_navigation(const Bases& b, std::size_t n, std::uint64_t seed,
                                            std::size_t max_doors, bool door_actions = false) {
  const model::Vocabulary& v = *b.vocabulary;
  std::mt19937_64 gen(seed);
  model::TabularRmdpBuilder builder(b.states, b.actions);
  const auto stay = builder.add_action(b.actions->id({*v.find_predicate("stay"), {}}));
  const auto rooms = v.constants_of(*v.find_type("room"));
  const auto doors = v.constants_of(*v.find_type("door"));
  auto p = [&](const char* name) { return *v.find_predicate(name); };
  std::vector<rmdp::ActionId> go_to(v.num_constants(), 0),
      pass(v.num_constants() * v.num_constants(), 0);
  if (door_actions)
    for (const auto d : doors) {
      go_to[d] = builder.add_action(b.actions->id({*v.find_predicate("goTo"), {d}}));
      for (const auto e : doors)
        pass[d * v.num_constants() + e] =
            builder.add_action(b.actions->id({*v.find_predicate("pass"), {d, e}}));
    }
  std::set<std::vector<rmdp::AtomId>> seen;
  std::vector<rmdp::StateId> all;
  for (std::size_t attempts = 0; seen.size() < n && attempts < 100 * n; ++attempts) {
    std::vector<rmdp::AtomId> atoms;
    const rmdp::ConstantId r = rooms[gen() % rooms.size()];
    atoms.push_back(b.states->id({p("inRoom"), {r}}));
    std::vector<rmdp::ConstantId> ds;
    const std::size_t k = gen() % (max_doors + 1);
    while (ds.size() < k) {
      const rmdp::ConstantId d = doors[gen() % doors.size()];
      if (std::find(ds.begin(), ds.end(), d) == ds.end()) ds.push_back(d);
    }
    for (const auto d : ds) {
      atoms.push_back(b.states->id({p("seeDoor"), {d}}));
      const auto rel = gen() % 3;
      if (rel == 1) atoms.push_back(b.states->id({p("appGoal"), {d}}));
      if (rel == 2) atoms.push_back(b.states->id({p("awayGoal"), {d}}));
    }
    for (const auto d : ds)
      for (const auto e : ds)
        if (d != e && gen() % 4 == 0) atoms.push_back(b.states->id({p("between"), {d, e}}));
    if (gen() % 3 == 0) atoms.push_back(b.states->id({p("nearGoal"), {}}));
    std::sort(atoms.begin(), atoms.end());
    if (!seen.insert(atoms).second) continue;
    const auto s = builder.add_state(model::StateDescription(atoms));
    builder.add_transition(s, stay, s, 1.0);
    if (door_actions) {
      std::vector<rmdp::ConstantId> targets = ds;
      const rmdp::ConstantId extra = doors[gen() % doors.size()];  // often unseen
      if (std::find(targets.begin(), targets.end(), extra) == targets.end())
        targets.push_back(extra);
      for (const auto d : targets) builder.add_transition(s, go_to[d], s, 1.0);
      for (const auto d : targets)
        for (const auto e : targets)
          if (gen() % 3 == 0)
            builder.add_transition(s, pass[d * v.num_constants() + e], s, 1.0);  // d == e too
    }
    all.push_back(s);
  }
  builder.set_initial_uniform(all);
  return builder.build();
}

inline std::shared_ptr<model::Vocabulary> random_navigation_vocabulary(std::size_t rooms,
                                                                       std::size_t doors) {
  auto v = std::make_shared<model::Vocabulary>();
  const auto object = v->add_type("object");
  const auto room = v->add_type("room", object), door = v->add_type("door", object);
  for (std::size_t i = 1; i <= rooms; ++i) v->add_constant("r" + std::to_string(i), room);
  for (std::size_t i = 1; i <= doors; ++i) v->add_constant("d" + std::to_string(i), door);
  v->add_predicate("inRoom", model::PredicateKind::state, {room});
  v->add_predicate("seeDoor", model::PredicateKind::state, {door});
  v->add_predicate("appGoal", model::PredicateKind::state, {object});
  v->add_predicate("awayGoal", model::PredicateKind::state, {object});
  v->add_predicate("between", model::PredicateKind::state, {door, door});
  v->add_predicate("nearGoal", model::PredicateKind::state, {});
  v->add_predicate("stay", model::PredicateKind::action, {});
  v->add_predicate("goTo", model::PredicateKind::action, {door});
  v->add_predicate("pass", model::PredicateKind::action, {door, door});
  return v;
}

}  // namespace rmdp::test
