// The elevators-like domain (domains/ppddl/elevators): a hand-written model of its dynamics
// against the PPDDL files compiled through rmdp. The domain exercises typing with `either` and a
// type of two supertypes (an attendant is a passenger and staff), a domain constant, negative,
// disjunctive, existential and universal formulas with equality, a universal conditional effect
// with a reward in it, nested probabilistic effects, and dead ends (a jammed car that nobody can
// repair).

#include <catch2/catch.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "reference_compare.hpp"
#include "reference_mdp.hpp"

using namespace rmdp::test;
namespace fs = std::filesystem;

namespace {

/// A problem: floors in order from the ground floor (adjacent floors are one apart), the cars'
/// floors, the passengers' floors and wishes (attendants, who are staff too, marked), and the
/// floors of the members of staff who are not passengers (they never move).
struct Person {
  std::string name;
  int from = 0;
  int wants = 0;
  bool staff = false;
};
struct Problem {
  std::vector<std::string> floors;
  std::vector<int> cars;
  std::vector<Person> passengers;
  std::vector<std::pair<std::string, int>> staff;
};

enum class Where { waiting, riding, delivered };
struct Passenger {
  Where where = Where::waiting;
  int index = 0;  // the floor (waiting) or the car (riding)
};
struct Building {
  std::vector<int> car_floor;
  std::vector<bool> jammed;
  std::vector<Passenger> passengers;
};

std::string car(int e) {
  return "e" + std::to_string(e + 1);
}

/// The domain's four actions, from its description: move one floor (0.8 there, 0.1 jammed, 0.1
/// stalled in place; cost 1), board a car on one's floor when it is not jammed and has fewer
/// than two riders, open the doors where a rider wants to get out (everyone who wants that floor
/// gets out; 10 each), repair a jammed car from inside it or from its floor (0.5; cost 2).
struct ElevatorDynamics {
  const Problem& problem;

  std::string floor(int f) const { return problem.floors[f]; }
  std::string key(const Building& b) const {
    std::vector<std::string> atoms;
    for (std::size_t e = 0; e < b.car_floor.size(); ++e) {
      atoms.push_back("at(" + car(static_cast<int>(e)) + "," + floor(b.car_floor[e]) + ")");
      if (b.jammed[e]) atoms.push_back("jammed(" + car(static_cast<int>(e)) + ")");
    }
    for (std::size_t p = 0; p < b.passengers.size(); ++p) {
      const std::string& name = problem.passengers[p].name;
      const Passenger& q = b.passengers[p];
      if (q.where == Where::waiting) atoms.push_back("at(" + name + "," + floor(q.index) + ")");
      if (q.where == Where::riding) atoms.push_back("inside(" + name + "," + car(q.index) + ")");
      if (q.where == Where::delivered) atoms.push_back("delivered(" + name + ")");
    }
    for (const auto& [name, f] : problem.staff)
      atoms.push_back("at(" + name + "," + floor(f) + ")");
    return make_state_key(atoms);
  }
  bool goal(const Building& b) const {
    for (const Passenger& p : b.passengers)
      if (p.where != Where::delivered) return false;
    return true;
  }
  bool riding(const Building& b, std::size_t p, int e) const {
    return b.passengers[p].where == Where::riding && b.passengers[p].index == e;
  }

  using Actions = std::vector<std::pair<std::string, std::vector<Branch<Building>>>>;

  void moves(const Building& b, int e, Actions& out) const {
    const int from = b.car_floor[e];
    if (b.jammed[e]) return;
    for (const int to : {from - 1, from + 1}) {
      if (to < 0 || to >= static_cast<int>(problem.floors.size())) continue;
      Building moved = b, jammed = b;
      moved.car_floor[e] = to;
      jammed.jammed[e] = true;
      out.push_back({"move(" + car(e) + "," + floor(from) + "," + floor(to) + ")",
                     {{moved, 0.8, -1.0}, {jammed, 0.1, -1.0}, {b, 0.1, -1.0}}});
    }
  }
  void boardings(const Building& b, int e, Actions& out) const {
    const int f = b.car_floor[e];
    int riders = 0;
    for (std::size_t p = 0; p < b.passengers.size(); ++p) riders += riding(b, p, e) ? 1 : 0;
    if (b.jammed[e] || riders >= 2) return;
    for (std::size_t p = 0; p < b.passengers.size(); ++p) {
      if (b.passengers[p].where != Where::waiting || b.passengers[p].index != f) continue;
      Building t = b;
      t.passengers[p] = {Where::riding, e};
      out.push_back({"board(" + problem.passengers[p].name + "," + car(e) + "," + floor(f) + ")",
                     {{t, 1.0, 0.0}}});
    }
  }
  void doors(const Building& b, int e, Actions& out) const {
    const int f = b.car_floor[e];
    Building t = b;
    double reward = 0.0;
    for (std::size_t p = 0; p < b.passengers.size(); ++p)
      if (riding(b, p, e) && problem.passengers[p].wants == f) {
        t.passengers[p] = {Where::delivered, 0};
        reward += 10.0;
      }
    if (reward > 0.0)
      out.push_back({"open_doors(" + car(e) + "," + floor(f) + ")", {{t, 1.0, reward}}});
  }
  void repairs(const Building& b, int e, Actions& out) const {
    const int f = b.car_floor[e];
    if (!b.jammed[e]) return;
    Building fixed = b;
    fixed.jammed[e] = false;
    const auto repair = [&](const std::string& who) {
      out.push_back({"repair(" + who + "," + car(e) + "," + floor(f) + ")",
                     {{fixed, 0.5, -2.0}, {b, 0.5, -2.0}}});
    };
    for (std::size_t p = 0; p < b.passengers.size(); ++p) {
      const Passenger& q = b.passengers[p];
      if (problem.passengers[p].staff &&
          (riding(b, p, e) || (q.where == Where::waiting && q.index == f)))
        repair(problem.passengers[p].name);
    }
    for (const auto& [name, at] : problem.staff)
      if (at == f) repair(name);
  }

  Actions actions(const Building& b) const {
    Actions out;
    for (int e = 0; e < static_cast<int>(b.car_floor.size()); ++e) {
      moves(b, e, out);
      boardings(b, e, out);
      doors(b, e, out);
      repairs(b, e, out);
    }
    return out;
  }
};

ReferenceMdp elevator_reference(const Problem& problem) {
  Building b;
  b.car_floor = problem.cars;
  b.jammed.assign(problem.cars.size(), false);
  for (const Person& p : problem.passengers) b.passengers.push_back({Where::waiting, p.from});
  return explore(ElevatorDynamics{problem}, b, 0.95);
}

// The problems of the files.
const Problem p01{{"ground", "f1", "f2"},
                  {0},
                  {{"p1", 0, 2, false}, {"p2", 2, 0, false}, {"a1", 1, 2, true}},
                  {}};
const Problem p02{
    {"ground", "f1", "f2", "f3"},
    {0, 3},
    {{"p1", 0, 3, false}, {"p2", 3, 0, false}, {"p3", 1, 2, false}, {"a1", 2, 0, true}},
    {{"s1", 1}}};

const fs::path elevators_dir = fs::path{RMDP_SOURCE_DIR} / "domains" / "ppddl" / "elevators";

}  // namespace

TEST_CASE("elevators reference: a jam nobody can repair strands the riders") {
  const ReferenceMdp m = elevator_reference(p01);
  CHECK(m.dead_ends() > 0);
  const double maxprob = reference_maxprob(m)[m.initial];
  CHECK(maxprob < 1.0);
  CHECK(maxprob > 0.5);
  // With a member of staff on every floor no jam is final: every passenger arrives surely.
  Problem staffed = p01;
  staffed.staff = {{"s1", 0}, {"s2", 1}, {"s3", 2}};
  const ReferenceMdp helped = elevator_reference(staffed);
  CHECK(helped.dead_ends() == 0);
  CHECK(reference_maxprob(helped)[helped.initial] == Approx(1.0).margin(1e-12));
}

TEST_CASE("elevators: the compiled PPDDL problems equal the reference model") {
  // The figures of docs/ppddl.md's table: states, goal states, dead ends, V*(b0), MAXPROB.
  const auto [problem, file, states, goals, dead_ends, v_star, maxprob] = GENERATE(
      table<const Problem*, const char*, std::size_t, std::size_t, std::size_t, const char*,
            const char*>({{&p01, "p01.pddl", 154, 4, 30, "14.941", "0.888889"},
                          {&p02, "p02.pddl", 14716, 60, 439, "16.5468", "0.987654"}}));
  INFO(file);
  if (!compared_in_this_build(states)) {
    SUCCEED("compared in the unsanitized build only");
    return;
  }
  const ReferenceMdp reference = elevator_reference(*problem);
  CHECK(reference.keys.size() == states);
  CHECK(reference.goal_states() == goals);
  CHECK(reference.dead_ends() == dead_ends);
  CHECK(six_digits(reference_values(reference)[reference.initial]) == v_star);
  CHECK(six_digits(reference_maxprob(reference)[reference.initial]) == maxprob);
  check_against_reference(compile_ppddl(elevators_dir / "domain.pddl", elevators_dir / file),
                          reference);
}
