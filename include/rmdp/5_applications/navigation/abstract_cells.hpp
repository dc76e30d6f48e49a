#pragma once
// The abstract state of each cell of a navigation map, for the pictures of render.hpp that colour
// the map by abstract state: which cells the abstraction treats alike.

#include <span>
#include <string>
#include <vector>

#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"

namespace rmdp::navigation {

/// One σ per cell of a map, as users number the abstract states (σ1 first), cell n at index n - 1,
/// and the canonical form of every σ in the paper's notation (`inRoom(X) ∧ seeDoor(Y)`).
struct CellSigmas {
  static constexpr int no_state = 0;  ///< a cell no state stands on
  static constexpr int mixed = -1;    ///< a cell whose states lie in more than one σ
  std::vector<int> sigma;             ///< per cell: a σ number (1, 2, ...), no_state or mixed
  std::vector<std::string> names;     ///< names[k - 1] is the canonical form of σk
  int at(int number) const { return sigma.at(static_cast<std::size_t>(number - 1)); }
  /// The number of the cells in σk.
  std::size_t cells_in(int k) const;
};

/// The σ of the states that stand on each cell of `map` (`cells` is cells_of_states(model, map)
/// of the abstraction's model). Throws std::invalid_argument when `cells` does not fit the
/// abstraction or names a cell that is not on `map`.
CellSigmas sigmas_of(const GridMap& map, const abstraction::Abstraction& abstraction,
                     std::span<const int> cells);

/// The character that stands for σk in the text map: 1-9, then a-z, then A-Z; `?` beyond σ61,
/// `*` for mixed, `#` for no_state (a wall).
char sigma_glyph(int k);

/// The colour of σk in the pictures, "#rrggbb": 24 colours told apart at a glance, repeated
/// beyond (each square also carries its σ number). White for mixed, light grey for no_state.
std::string sigma_colour(int k);

/// Whether black text reads better than white on the colour `hex` ("#rrggbb").
bool is_light_colour(const std::string& hex);

/// The map as text coloured by abstract state, one line per row, each ending in '\n'. Plain view
/// (numbers false): one character per square, `#` for a wall and sigma_glyph() otherwise. Number
/// view: four characters per square, ` ###` for a wall and the σ number right-aligned (` *` for
/// mixed). With `colour`, every free square has its σ's colour as ANSI (24-bit) background and
/// each line ends by resetting the colours. Throws std::invalid_argument when `sigmas` does not
/// fit `map`.
std::string render_sigmas_ascii(const GridMap& map, const CellSigmas& sigmas, bool numbers = false,
                                bool colour = false);

/// The legend of render_sigmas_ascii(): one line per σ that has a cell, `  G  σk = NAME  (N cells)`
/// with G its glyph (its colour with `colour`), and a line for mixed cells if any. σ without a
/// cell on the map are not listed: the line before the legend says how many there are.
std::string sigma_legend(const CellSigmas& sigmas, bool colour = false);

}  // namespace rmdp::navigation
