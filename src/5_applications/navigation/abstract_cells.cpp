#include "rmdp/5_applications/navigation/abstract_cells.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "rmdp/3_abstraction/abstraction/numbering.hpp"

namespace rmdp::navigation {

namespace {

// Kelly's colours of maximum contrast, then a few more of Tableau's: neighbouring σ numbers
// differ in hue, and none is the walls' light grey.
constexpr const char* palette[] = {
    "#f3c300", "#875692", "#f38400", "#a1caf1", "#be0032", "#c2b280", "#008856", "#e68fac",
    "#0067a5", "#f99379", "#604e97", "#f6a600", "#b3446c", "#dcd300", "#882d17", "#8db600",
    "#654522", "#e25822", "#2b3d26", "#17becf", "#aec7e8", "#ff9896", "#c5b0d5", "#7f7f7f"};
constexpr int palette_size = sizeof palette / sizeof palette[0];

}  // namespace

std::size_t CellSigmas::cells_in(int k) const {
  return static_cast<std::size_t>(std::count(sigma.begin(), sigma.end(), k));
}

CellSigmas sigmas_of(const GridMap& map, const abstraction::Abstraction& abstraction,
                     std::span<const int> cells) {
  if (cells.size() != abstraction.num_states())
    throw std::invalid_argument("the cells of " + std::to_string(cells.size()) +
                                " states do not fit an abstraction of " +
                                std::to_string(abstraction.num_states()) + " states");
  CellSigmas out;
  out.sigma.assign(map.num_cells(), CellSigmas::no_state);
  for (StateId s = 0; s < cells.size(); ++s) {
    const int n = cells[s];
    if (n < 1 || static_cast<std::size_t>(n) > map.num_cells())
      throw std::invalid_argument("state " + std::to_string(s) + " stands on " + std::to_string(n) +
                                  ", not a cell of the map");
    const int k = static_cast<int>(abstraction::display_number(abstraction.sigma_of(s)));
    int& cell = out.sigma[static_cast<std::size_t>(n - 1)];
    cell = cell == CellSigmas::no_state || cell == k ? k : CellSigmas::mixed;
  }
  for (abstraction::AbstractStateId sigma = 0; sigma < abstraction.num_abstract_states(); ++sigma)
    out.names.push_back(abstraction.state_name(sigma));
  return out;
}

char sigma_glyph(int k) {
  if (k == CellSigmas::no_state) return '#';
  if (k == CellSigmas::mixed) return '*';
  if (k >= 1 && k <= 9) return static_cast<char>('0' + k);
  if (k >= 10 && k < 36) return static_cast<char>('a' + (k - 10));
  if (k >= 36 && k < 62) return static_cast<char>('A' + (k - 36));
  return '?';
}

std::string sigma_colour(int k) {
  if (k == CellSigmas::no_state) return "#d0d0d0";
  if (k < 1) return "#ffffff";
  return palette[(k - 1) % palette_size];
}

bool is_light_colour(const std::string& hex) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16);
  const int g = std::stoi(hex.substr(3, 2), nullptr, 16);
  const int b = std::stoi(hex.substr(5, 2), nullptr, 16);
  return 299 * r + 587 * g + 114 * b > 128000;
}

namespace {

// The ANSI escape that sets the background to `hex` ("#rrggbb") and the text to black or white,
// whichever reads better on it.
std::string ansi_colours(const std::string& hex) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16);
  const int g = std::stoi(hex.substr(3, 2), nullptr, 16);
  const int b = std::stoi(hex.substr(5, 2), nullptr, 16);
  return "\x1b[48;2;" + std::to_string(r) + ";" + std::to_string(g) + ";" + std::to_string(b) +
         (is_light_colour(hex) ? ";38;2;0;0;0m" : ";38;2;255;255;255m");
}

constexpr const char* ansi_reset = "\x1b[0m";

}  // namespace

std::string render_sigmas_ascii(const GridMap& map, const CellSigmas& sigmas, bool numbers,
                                bool colour) {
  if (sigmas.sigma.size() != map.num_cells())
    throw std::invalid_argument("the abstract states of " + std::to_string(sigmas.sigma.size()) +
                                " cells do not fit a map of " + std::to_string(map.num_cells()));
  std::string out;
  for (std::size_t r = 0; r < map.num_rows(); ++r) {
    std::string current;  // the colours the last square set, to be reset before a wall
    for (std::size_t c = 0; c < map.num_cols(); ++c) {
      const auto n = map.number_at(static_cast<int>(r), static_cast<int>(c));
      const int k = n ? sigmas.at(*n) : CellSigmas::no_state;
      std::string square;
      if (!numbers) {
        square = std::string(1, sigma_glyph(k));
      } else if (k == CellSigmas::no_state) {
        square = " ###";
      } else if (k == CellSigmas::mixed) {
        square = "   *";
      } else {
        char field[16];
        std::snprintf(field, sizeof field, "%4d", k);
        square = field;
      }
      const std::string wanted =
          colour && k != CellSigmas::no_state ? ansi_colours(sigma_colour(k)) : std::string();
      if (wanted != current) {
        out += wanted.empty() ? std::string(ansi_reset) : wanted;
        current = wanted;
      }
      out += square;
    }
    if (!current.empty()) out += ansi_reset;
    out += '\n';
  }
  return out;
}

std::string sigma_legend(const CellSigmas& sigmas, bool colour) {
  std::string out;
  const auto line = [&](int k, const std::string& what) {
    const std::size_t n = sigmas.cells_in(k);
    if (n == 0) return;
    const std::string glyph(1, sigma_glyph(k));
    out += "  " + (colour ? ansi_colours(sigma_colour(k)) + glyph + ansi_reset : glyph) + "  " +
           what + "  (" + std::to_string(n) + (n == 1 ? " cell)\n" : " cells)\n");
  };
  for (std::size_t i = 0; i < sigmas.names.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    line(k, "σ" + std::to_string(k) + " = " + sigmas.names[i]);
  }
  line(CellSigmas::mixed, "more than one σ");
  return out;
}

}  // namespace rmdp::navigation
