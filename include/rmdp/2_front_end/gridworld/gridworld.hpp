#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::gridworld {

/// One move of the agent: a named displacement (dx to the east, dy to the south).
struct Move {
  std::string name;
  int dx = 0;
  int dy = 0;
};

/// A grid world written as ASCII art: '#' is a wall, '.' a free cell, 'G' the goal cell.
struct GridworldSpec {
  std::string map;
  std::vector<Move> moves;
  /// Probability that a move fails and the agent stays where it is (0: deterministic).
  double slip = 0.0;
  double goal_reward = 1.0;
  double discount = 0.95;
  std::size_t horizon = 500;
};

/// The four compass moves north, east, south, west.
std::vector<Move> compass_moves();
/// Ten moves: the eight king moves plus a jump of two cells north and south (the benchmark's).
std::vector<Move> ten_moves();
/// The shipped 184-cell map: two rooms and a corridor, goal in the top right room.
std::string_view default_map();

/// Compiles a grid world into a relational TabularRmdp.
///
/// Vocabulary: types `cell` and `direction`; constants c1..cN (free cells numbered row by row,
/// left to right; state id i is cell c(i+1)) and one per move; state predicate at(cell); action
/// predicate move(direction). A move is allowed when it lands on a free cell inside the map. R =
/// goal_reward on entering the goal, which is absorbing; b0 uniform over the non-goal cells. Throws
/// rmdp::Error on a malformed map (no goal, several goals, unknown characters, ragged rows).
model::TabularRmdp make_gridworld(const GridworldSpec& spec);

/// The spec of the shipped grid world: default_map() with the ten moves.
GridworldSpec default_gridworld_spec(double slip = 0.0);
/// make_gridworld(default_gridworld_spec(slip)).
model::TabularRmdp make_default_gridworld(double slip = 0.0);

/// Renders the map with one character per cell chosen by `glyph(cell index 0..N-1)`; walls as '#'.
std::string render(const GridworldSpec& spec, const std::vector<std::string>& cell_glyphs);

}  // namespace rmdp::gridworld
