#pragma once
// The navigation map (domains/navigation.map, format in docs/navigation.md) read in C++: the free
// cells with their position, number, region, door and marker, independently of the Prolog KB that
// reads the same file; and the link from a compiled task's states to the cells (the fluent at/1).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::navigation {

/// A map file that cannot be read or is malformed, or a model whose states do not name map cells.
/// what() names the file and, for a malformed row, its line: `FILE:LINE: error: REASON`.
class MapError : public Error {
 public:
  using Error::Error;
};

/// What a free cell is part of. A door cell belongs to the one room it touches (the KB's inRoom),
/// a marker cell to its corridor; `kind` keeps the door apart so that pictures can draw it.
enum class RegionKind { room, corridor, door };

/// One free cell of the map.
struct Cell {
  int number = 0;  ///< 1 .. number of free cells, row-major (the domain's cell constants)
  int row = 0;     ///< 0 = top row
  int col = 0;     ///< 0 = left column
  char symbol =
      '#';  ///< the map character: a room letter, a corridor letter, '+' or a marker digit
  RegionKind kind = RegionKind::room;
  /// k of room r<k> (rooms and doors) or corridor c<k> (corridors, markers included).
  int region = 0;
  int door = 0;    ///< k of door d<k> (numbered in cell order), 0 when the cell is no door
  int marker = 0;  ///< k of marker m<k> (numbered in cell order), 0 when the cell holds none
};

/// The grid of a navigation map: every character of every row, and the free cells numbered as the
/// domain numbers them. Immutable once read; cheap queries by number or position.
class GridMap {
 public:
  /// Parses the text of a map file; `source` names it in error messages. The rows are the lines
  /// that start with '"' (the characters up to the next '"'); every row must have the same length,
  /// the border must be wall, every character must be one of `#`, `A`..`Z`, `a`..`z`, `+`,
  /// `1`..`9`, and a door must touch exactly one room cell and one corridor cell. Throws MapError.
  static GridMap parse(std::string_view text, const std::string& source);

  std::size_t num_rows() const { return rows_.size(); }
  std::size_t num_cols() const { return rows_.empty() ? 0 : rows_.front().size(); }
  /// The map's rows as written in the file.
  const std::vector<std::string>& rows() const { return rows_; }
  /// The free cells, cell n at index n - 1.
  const std::vector<Cell>& cells() const { return cells_; }
  std::size_t num_cells() const { return cells_.size(); }
  /// Cell n (1 <= n <= num_cells(); throws std::out_of_range otherwise).
  const Cell& cell(int number) const;
  /// The number of the free cell at (row, col), or nothing for a wall or a position off the map.
  std::optional<int> number_at(int row, int col) const;
  /// The free 4-neighbours of cell n, in the order north, east, south, west.
  std::vector<int> neighbours(int number) const;

 private:
  std::vector<std::string> rows_;
  std::vector<Cell> cells_;
  std::vector<int> number_;  // per row * num_cols() + col: the cell number, 0 for a wall
};

/// Reads and parses a map file (GridMap::parse). Throws MapError, also when the file cannot be
/// read.
GridMap load_map(const std::filesystem::path& path);

/// The cell of every state of a compiled navigation task: the number n of its atom at(n), per
/// StateId. Throws MapError naming the state when a state has no at/1 atom, or more than one, or
/// its argument is not a cell of `map`.
std::vector<int> cells_of_states(const model::TabularRmdp& model, const GridMap& map);

}  // namespace rmdp::navigation
