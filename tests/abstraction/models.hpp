#pragma once
// Hand-made relational models for the abstraction tests, written in the paper's notation.

#include <algorithm>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/abstraction/abstract_state.hpp"
#include "rmdp/core/herbrand_base.hpp"
#include "rmdp/core/state_description.hpp"
#include "rmdp/core/tabular_rmdp.hpp"
#include "rmdp/core/vocabulary.hpp"

namespace rmdp::test {

/// A vocabulary with its two Herbrand bases.
struct Bases {
  std::shared_ptr<core::Vocabulary> vocabulary;
  std::shared_ptr<core::HerbrandBase> states, actions;

  explicit Bases(std::shared_ptr<core::Vocabulary> v)
      : vocabulary(std::move(v)),
        states(std::make_shared<core::HerbrandBase>(vocabulary, core::PredicateKind::state)),
        actions(std::make_shared<core::HerbrandBase>(vocabulary, core::PredicateKind::action)) {}

  /// `inRoom(r1) ∧ seeDoor(d2)` (or `⊤`) as a ground description.
  core::StateDescription state(const std::string& text) const {
    const abstraction::AbstractState s = abstraction::parse_abstract_state(text, *vocabulary);
    std::vector<core::AtomId> ids;
    for (const auto& a : s.atoms) {
      core::Atom atom{a.predicate, {}};
      for (const auto& t : a.arguments) atom.arguments.push_back(t.index);
      ids.push_back(states->id(atom));
    }
    return core::StateDescription(ids);
  }
  /// `goToDoorAppGoal(d1)` as an action atom id.
  core::AtomId action(const std::string& text) const {
    const abstraction::AbstractAction a = abstraction::parse_abstract_action(text, *vocabulary);
    core::Atom atom{a.predicate, {}};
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

inline core::TabularRmdp make_listed(const Bases& b, const std::vector<ListedState>& states,
                                     const std::vector<std::string>& actions) {
  core::TabularRmdpBuilder builder(b.states, b.actions);
  for (const ListedState& s : states)
    builder.add_state(b.state(s.description), s.goal ? 1.0 : 0.0, s.goal);
  std::vector<core::AtomId> action_atoms;
  for (const std::string& a : actions) {
    action_atoms.push_back(b.action(a));
    builder.add_action(action_atoms.back());
  }
  std::vector<core::StateId> initial;
  for (core::StateId s = 0; s < states.size(); ++s) {
    if (states[s].goal) continue;
    initial.push_back(s);
    for (const std::string& a : states[s].actions) {
      core::ActionId id = 0;
      while (actions[id] != a) ++id;
      builder.add_transition(
          s, id, states[s].next < 0 ? s : static_cast<core::StateId>(states[s].next), 1.0);
    }
  }
  builder.set_initial_uniform(initial);
  builder.set_horizon(50);
  return builder.build();
}

/// The robot navigation vocabulary of Section 5.1 (a fragment), declared in `order` 0 or 1: the
/// second declares types, constants and predicates in reverse, to check that nothing depends on
/// ids.
inline std::shared_ptr<core::Vocabulary> navigation_vocabulary(int order = 0) {
  auto v = std::make_shared<core::Vocabulary>();
  const core::TypeId object = v->add_type("object");
  std::vector<std::pair<std::string, core::TypeId>> types;
  const char* type_names[] = {"room", "door", "corridor"};
  std::vector<core::TypeId> ids(3);
  for (int k = 0; k < 3; ++k) {
    const int i = order == 0 ? k : 2 - k;
    ids[i] = v->add_type(type_names[i], object);
  }
  const core::TypeId room = ids[0], door = ids[1], corridor = ids[2];
  std::vector<std::pair<std::string, core::TypeId>> constants = {
      {"r1", room}, {"r2", room}, {"d1", door}, {"d2", door}, {"d3", door}, {"c1", corridor}};
  if (order) std::reverse(constants.begin(), constants.end());
  for (const auto& [name, type] : constants) v->add_constant(name, type);
  struct P {
    const char* name;
    core::PredicateKind kind;
    std::vector<core::TypeId> args;
  };
  std::vector<P> predicates = {{"inRoom", core::PredicateKind::state, {room}},
                               {"inCorridor", core::PredicateKind::state, {corridor}},
                               {"seeDoor", core::PredicateKind::state, {door}},
                               {"nearGoal", core::PredicateKind::state, {}},
                               {"appGoal", core::PredicateKind::state, {object}},
                               {"awayGoal", core::PredicateKind::state, {object}},
                               {"goToDoorAppGoal", core::PredicateKind::action, {door}},
                               {"goToDoorAwayGoal", core::PredicateKind::action, {door}},
                               {"goToEmptyAppGoal", core::PredicateKind::action, {}}};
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
  core::TabularRmdp model;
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
inline core::TabularRmdp random_navigation(const Bases& b, std::size_t n, std::uint64_t seed,
                                           std::size_t max_doors, bool door_actions = false) {
  const core::Vocabulary& v = *b.vocabulary;
  std::mt19937_64 gen(seed);
  core::TabularRmdpBuilder builder(b.states, b.actions);
  const auto stay = builder.add_action(b.actions->id({*v.find_predicate("stay"), {}}));
  const auto rooms = v.constants_of(*v.find_type("room"));
  const auto doors = v.constants_of(*v.find_type("door"));
  auto p = [&](const char* name) { return *v.find_predicate(name); };
  std::vector<core::ActionId> go_to(v.num_constants(), 0),
      pass(v.num_constants() * v.num_constants(), 0);
  if (door_actions)
    for (const auto d : doors) {
      go_to[d] = builder.add_action(b.actions->id({*v.find_predicate("goTo"), {d}}));
      for (const auto e : doors)
        pass[d * v.num_constants() + e] =
            builder.add_action(b.actions->id({*v.find_predicate("pass"), {d, e}}));
    }
  std::set<std::vector<core::AtomId>> seen;
  std::vector<core::StateId> all;
  for (std::size_t attempts = 0; seen.size() < n && attempts < 100 * n; ++attempts) {
    std::vector<core::AtomId> atoms;
    const core::ConstantId r = rooms[gen() % rooms.size()];
    atoms.push_back(b.states->id({p("inRoom"), {r}}));
    std::vector<core::ConstantId> ds;
    const std::size_t k = gen() % (max_doors + 1);
    while (ds.size() < k) {
      const core::ConstantId d = doors[gen() % doors.size()];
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
    const auto s = builder.add_state(core::StateDescription(atoms));
    builder.add_transition(s, stay, s, 1.0);
    if (door_actions) {
      std::vector<core::ConstantId> targets = ds;
      const core::ConstantId extra = doors[gen() % doors.size()];  // often unseen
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

inline std::shared_ptr<core::Vocabulary> random_navigation_vocabulary(std::size_t rooms,
                                                                      std::size_t doors) {
  auto v = std::make_shared<core::Vocabulary>();
  const auto object = v->add_type("object");
  const auto room = v->add_type("room", object), door = v->add_type("door", object);
  for (std::size_t i = 1; i <= rooms; ++i) v->add_constant("r" + std::to_string(i), room);
  for (std::size_t i = 1; i <= doors; ++i) v->add_constant("d" + std::to_string(i), door);
  v->add_predicate("inRoom", core::PredicateKind::state, {room});
  v->add_predicate("seeDoor", core::PredicateKind::state, {door});
  v->add_predicate("appGoal", core::PredicateKind::state, {object});
  v->add_predicate("awayGoal", core::PredicateKind::state, {object});
  v->add_predicate("between", core::PredicateKind::state, {door, door});
  v->add_predicate("nearGoal", core::PredicateKind::state, {});
  v->add_predicate("stay", core::PredicateKind::action, {});
  v->add_predicate("goTo", core::PredicateKind::action, {door});
  v->add_predicate("pass", core::PredicateKind::action, {door, door});
  return v;
}

}  // namespace rmdp::test
