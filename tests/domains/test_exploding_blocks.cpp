// Exploding blocks world (domains/ppddl/exploding_blocks, domain and problem in one file as in
// the 2008 competition): a hand-written model of its dynamics against the PPDDL files compiled
// through rmdp. A variant without the (not (= ?b1 ?b2)) of put-on-block (the competition's text)
// checks mdpsim's grounding: two parameters may take the same object unless (= ...) forbids it.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "reference_compare.hpp"
#include "reference_mdp.hpp"
#include "support/test_support.hpp"

using namespace rmdp::test;
namespace fs = std::filesystem;

namespace {

constexpr int on_table = -1;
constexpr int held = -2;

/// Where each block is (on_table, held, or the block it is on), which blocks are clear, and the
/// detonation flags, as the domain's fluents keep them.
struct Blocks {
  std::vector<int> on;
  std::vector<bool> clear, detonated, destroyed;
  bool emptyhand = true;
  bool table_destroyed = false;
};

struct Problem {
  int blocks = 0;
  std::vector<int> initial_on;
  std::vector<std::pair<int, int>> goal;  // (block, what it is on: a block or on_table)
};

std::string block(int b) {
  return "b" + std::to_string(b + 1);
}

/// The domain's four actions, from its description. A held block stays clear (pick-up does not
/// delete it). put-down detonates a block that has not detonated with probability 2/5, destroying
/// the table; put-on-block with probability 1/10, destroying the block below; a block that has
/// detonated already makes the branch change nothing, so it merges with the other outcome.
struct ExplodingDynamics {
  const Problem& problem;
  bool same_block_allowed = false;  // put-on-block without (not (= ?b1 ?b2))

  std::string key(const Blocks& s) const {
    std::vector<std::string> atoms;
    if (s.emptyhand) atoms.push_back("emptyhand");
    if (!s.table_destroyed) atoms.push_back("no_destroyed_table");
    for (int b = 0; b < problem.blocks; ++b) {
      if (s.on[b] == on_table)
        atoms.push_back("on_table(" + block(b) + ")");
      else if (s.on[b] == held)
        atoms.push_back("holding(" + block(b) + ")");
      else
        atoms.push_back("on(" + block(b) + "," + block(s.on[b]) + ")");
      if (s.clear[b]) atoms.push_back("clear(" + block(b) + ")");
      if (!s.detonated[b]) atoms.push_back("no_detonated(" + block(b) + ")");
      if (!s.destroyed[b]) atoms.push_back("no_destroyed(" + block(b) + ")");
    }
    return make_state_key(atoms);
  }
  bool goal(const Blocks& s) const {
    for (const auto& [b, below] : problem.goal)
      if (s.on[b] != below) return false;
    return true;
  }
  double entry_reward(const Blocks& s) const { return goal(s) ? 1.0 : 0.0; }
  Branch<Blocks> branch(const Blocks& s, double p) const { return {s, p, entry_reward(s)}; }

  std::vector<std::pair<std::string, std::vector<Branch<Blocks>>>> actions(const Blocks& s) const {
    std::vector<std::pair<std::string, std::vector<Branch<Blocks>>>> out;
    const int n = problem.blocks;
    for (int b = 0; b < n; ++b) {
      if (s.emptyhand && s.clear[b] && !s.destroyed[b] && s.on[b] >= 0) {
        Blocks t = s;
        t.clear[s.on[b]] = true;
        t.on[b] = held;
        t.emptyhand = false;
        out.push_back({"pick_up(" + block(b) + "," + block(s.on[b]) + ")", {branch(t, 1.0)}});
      }
      if (s.emptyhand && s.clear[b] && !s.destroyed[b] && s.on[b] == on_table) {
        Blocks t = s;
        t.on[b] = held;
        t.emptyhand = false;
        out.push_back({"pick_up_from_table(" + block(b) + ")", {branch(t, 1.0)}});
      }
      if (s.on[b] == held && !s.table_destroyed) {
        Blocks t = s;
        t.on[b] = on_table;
        t.emptyhand = true;
        Blocks boom = t;
        if (!s.detonated[b]) boom.table_destroyed = boom.detonated[b] = true;
        out.push_back({"put_down(" + block(b) + ")", {branch(t, 0.6), branch(boom, 0.4)}});
      }
      for (int below = 0; below < n; ++below) {
        if (s.on[b] != held || !s.clear[below] || s.destroyed[below]) continue;
        if (below == b && !same_block_allowed) continue;
        Blocks t = s;
        t.on[b] = below;
        t.emptyhand = true;
        t.clear[below] = false;
        Blocks boom = t;
        if (!s.detonated[b]) boom.destroyed[below] = boom.detonated[b] = true;
        out.push_back({"put_on_block(" + block(b) + "," + block(below) + ")",
                       {branch(t, 0.9), branch(boom, 0.1)}});
      }
    }
    return out;
  }
};

ReferenceMdp exploding_reference(const Problem& problem, bool same_block_allowed = false) {
  Blocks s;
  s.on = problem.initial_on;
  s.clear.assign(problem.blocks, true);
  for (int b = 0; b < problem.blocks; ++b)
    if (s.on[b] >= 0) s.clear[s.on[b]] = false;
  s.detonated.assign(problem.blocks, false);
  s.destroyed.assign(problem.blocks, false);
  return explore(ExplodingDynamics{problem, same_block_allowed}, s, 0.95);
}

// The problems of the files, blocks numbered from 0 (b1 is 0).
const Problem p01{3, {1, on_table, on_table}, {{1, 2}, {2, 0}}};
const Problem p02{4, {1, 2, on_table, on_table}, {{2, 0}, {1, 3}}};
const Problem p03{5, {3, on_table, 1, 4, on_table}, {{1, 3}, {3, on_table}}};

const fs::path blocks_dir = fs::path{RMDP_SOURCE_DIR} / "domains" / "ppddl" / "exploding_blocks";

}  // namespace

TEST_CASE("exploding blocks world reference: what a detonation can and cannot spoil") {
  // p01 (b1 on b2; build b2 on b3 on b1): a detonation never spoils the put that causes it, so
  // b1 down, b3 onto b1, b2 onto b3 reaches the goal surely in six steps: V* = 0.95^5.
  const ReferenceMdp m = exploding_reference(p01);
  CHECK(reference_maxprob(m)[m.initial] == Approx(1.0).margin(1e-12));
  CHECK(reference_values(m)[m.initial] == Approx(std::pow(0.95, 5)).margin(1e-12));
  CHECK(m.dead_ends() > 0);  // a block held when the table and every clear block are destroyed
  // Allowing a block onto itself adds states: the block put on itself can never move again.
  CHECK(exploding_reference(p01, true).keys.size() > m.keys.size());
}

TEST_CASE("exploding blocks world: the compiled PPDDL problems equal the reference model") {
  // The figures of docs/ppddl.md's table: states, goal states, dead ends, V*(b0), MAXPROB.
  const auto [problem, file, states, goals, dead_ends, v_star, maxprob] = GENERATE(
      table<const Problem*, const char*, std::size_t, std::size_t, std::size_t, const char*,
            const char*>({{&p01, "p01.pddl", 282, 12, 15, "0.773781", "1"},
                          {&p02, "p02.pddl", 4459, 94, 224, "0.773781", "1"},
                          {&p03, "p03.pddl", 81693, 1070, 3882, "0.567224", "0.9"}}));
  INFO(file);
  if (!compared_in_this_build(states)) {
    SUCCEED("compared in the unsanitized build only");
    return;
  }
  const ReferenceMdp reference = exploding_reference(*problem);
  CHECK(reference.keys.size() == states);
  CHECK(reference.goal_states() == goals);
  CHECK(reference.dead_ends() == dead_ends);
  CHECK(six_digits(reference_values(reference)[reference.initial]) == v_star);
  CHECK(six_digits(reference_maxprob(reference)[reference.initial]) == maxprob);
  check_against_reference(compile_ppddl(blocks_dir / file), reference);
}

TEST_CASE("exploding blocks world: put-on-block without (= ...) may put a block on itself") {
  // The competition's put-on-block: mdpsim grounds ?b1 and ?b2 to the same block too.
  const std::string text = read_text(blocks_dir / "p01.pddl");
  const std::string guarded = "(no-destroyed ?b2) (not (= ?b1 ?b2))";
  const auto at = text.find(guarded);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(guarded, at + 1) == std::string::npos);
  std::string unguarded = text;
  unguarded.replace(at, guarded.size(), "(no-destroyed ?b2)");
  const fs::path file = fs::temp_directory_path() / "rmdp-exploding-unguarded.pddl";
  {
    std::ofstream out(file, std::ios::binary);
    out << unguarded;
  }
  check_against_reference(compile_ppddl(file), exploding_reference(p01, true));
  fs::remove(file);
}
