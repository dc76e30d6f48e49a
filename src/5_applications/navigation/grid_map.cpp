#include "rmdp/5_applications/navigation/grid_map.hpp"

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rmdp::navigation {
namespace {

bool is_room(char c) {
  return c >= 'A' && c <= 'Z';
}
bool is_corridor_letter(char c) {
  return c >= 'a' && c <= 'z';
}
bool is_marker(char c) {
  return c >= '1' && c <= '9';
}
bool is_free(char c) {
  return c == '+' || is_room(c) || is_corridor_letter(c) || is_marker(c);
}

[[noreturn]] void fail_at(const std::string& source, std::size_t line, const std::string& reason) {
  throw MapError(source + ":" + std::to_string(line) + ": error: " + reason);
}

// The quoted lines of the file ("...") as rows, with the file line of each, for messages.
std::vector<std::string> read_rows(std::string_view text, const std::string& source,
                                   std::vector<std::size_t>& line_of) {
  std::vector<std::string> rows;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, end - start);
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty() && line.front() == '"') {
      const std::size_t close = line.find('"', 1);
      if (close == std::string_view::npos)
        fail_at(source, line_number, "a map row without its closing '\"'");
      rows.emplace_back(line.substr(1, close - 1));
      line_of.push_back(line_number);
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return rows;
}

// Every row as wide as the first, only known characters, and wall all around.
void check_rows(const std::vector<std::string>& rows, const std::vector<std::size_t>& line_of,
                const std::string& source) {
  const std::size_t width = rows.front().size();
  const std::size_t height = rows.size();
  for (std::size_t r = 0; r < height; ++r) {
    const std::string& row = rows[r];
    if (row.size() != width)
      fail_at(source, line_of[r],
              "row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                  " characters, the first row " + std::to_string(width));
    for (std::size_t c = 0; c < width; ++c) {
      const char ch = row[c];
      if (ch != '#' && !is_free(ch))
        fail_at(source, line_of[r],
                std::string("unknown character '") + ch + "' in column " + std::to_string(c));
      const bool border = r == 0 || c == 0 || r + 1 == height || c + 1 == width;
      if (border && ch != '#')
        fail_at(source, line_of[r],
                "the border must be wall, found '" + std::string(1, ch) + "' in column " +
                    std::to_string(c));
    }
  }
}

}  // namespace

GridMap GridMap::parse(std::string_view text, const std::string& source) {
  GridMap map;
  std::vector<std::size_t> line_of;  // the file line of each row, for messages
  map.rows_ = read_rows(text, source, line_of);
  if (map.rows_.empty()) throw MapError(source + ": error: no map rows (lines starting with '\"')");
  check_rows(map.rows_, line_of, source);
  const std::size_t width = map.rows_.front().size();
  const std::size_t height = map.rows_.size();

  map.number_.assign(width * height, 0);
  int doors = 0, markers = 0;
  for (std::size_t r = 0; r < height; ++r)
    for (std::size_t c = 0; c < width; ++c) {
      const char ch = map.rows_[r][c];
      if (ch == '#') continue;
      Cell cell;
      cell.number = static_cast<int>(map.cells_.size()) + 1;
      cell.row = static_cast<int>(r);
      cell.col = static_cast<int>(c);
      cell.symbol = ch;
      if (is_room(ch)) {
        cell.kind = RegionKind::room;
        cell.region = ch - 'A' + 1;
      } else if (is_corridor_letter(ch)) {
        cell.kind = RegionKind::corridor;
        cell.region = ch - 'a' + 1;
      } else if (is_marker(ch)) {
        cell.kind = RegionKind::corridor;
        cell.region = ch - '0';
        cell.marker = ++markers;
      } else {
        cell.kind = RegionKind::door;
        cell.door = ++doors;  // its room is known once every neighbour is read, below
      }
      map.number_[r * width + c] = cell.number;
      map.cells_.push_back(cell);
    }

  // A door belongs to the one room it touches and opens onto the one corridor cell it touches.
  for (Cell& cell : map.cells_) {
    if (cell.kind != RegionKind::door) continue;
    std::set<int> rooms;
    int corridor_cells = 0;
    for (const int n : map.neighbours(cell.number)) {
      const Cell& next = map.cells_[static_cast<std::size_t>(n - 1)];
      if (next.kind == RegionKind::room) rooms.insert(next.region);
      if (next.kind == RegionKind::corridor) ++corridor_cells;
    }
    if (rooms.size() != 1 || corridor_cells != 1)
      fail_at(source, line_of[static_cast<std::size_t>(cell.row)],
              "the door in column " + std::to_string(cell.col) + " (cell " +
                  std::to_string(cell.number) + ") touches " + std::to_string(rooms.size()) +
                  " rooms and " + std::to_string(corridor_cells) +
                  " corridor cells, expected one of each");
    cell.region = *rooms.begin();
  }
  return map;
}

const Cell& GridMap::cell(int number) const {
  if (number < 1 || static_cast<std::size_t>(number) > cells_.size())
    throw std::out_of_range("no cell " + std::to_string(number) + " in a map of " +
                            std::to_string(cells_.size()) + " cells");
  return cells_[static_cast<std::size_t>(number - 1)];
}

std::optional<int> GridMap::number_at(int row, int col) const {
  if (row < 0 || col < 0 || static_cast<std::size_t>(row) >= num_rows() ||
      static_cast<std::size_t>(col) >= num_cols())
    return std::nullopt;
  const int n = number_[static_cast<std::size_t>(row) * num_cols() + static_cast<std::size_t>(col)];
  if (n == 0) return std::nullopt;
  return n;
}

std::vector<int> GridMap::neighbours(int number) const {
  const Cell& c = cell(number);
  std::vector<int> out;
  for (const auto& [dr, dc] : {std::pair{-1, 0}, {0, 1}, {1, 0}, {0, -1}})
    if (const auto n = number_at(c.row + dr, c.col + dc)) out.push_back(*n);
  return out;
}

GridMap load_map(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path.string() + ": error: cannot read the map file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw MapError(path.string() + ": error: cannot read the map file");
  return GridMap::parse(text.str(), path.string());
}

std::vector<int> cells_of_states(const model::TabularRmdp& model, const GridMap& map) {
  const model::Vocabulary& vocabulary = model.vocabulary();
  const auto at = vocabulary.find_predicate("at");
  std::vector<int> cells(model.num_states(), 0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    int found = 0;
    for (const AtomId id : model.state_description(s).atoms()) {
      const model::Atom atom = model.state_atoms().atom(id);
      if (!at || atom.predicate != *at || atom.arguments.size() != 1) continue;
      if (found != 0)
        throw MapError("state " + std::to_string(s) + " (" + model.state_name(s) +
                       ") has more than one at/1 atom");
      const std::string& name = vocabulary.constant(atom.arguments[0]).name;
      int n = 0;
      const auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), n);
      if (ec != std::errc() || end != name.data() + name.size() || n < 1 ||
          static_cast<std::size_t>(n) > map.num_cells())
        throw MapError("state " + std::to_string(s) + " is at(" + name +
                       "), which is not a cell of the map (1 .. " +
                       std::to_string(map.num_cells()) + ")");
      found = n;
    }
    if (found == 0)
      throw MapError("state " + std::to_string(s) + " (" + model.state_name(s) +
                     ") has no at(CELL) atom: not a navigation state");
    cells[s] = found;
  }
  return cells;
}

}  // namespace rmdp::navigation
