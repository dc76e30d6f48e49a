#include "rmdp/2_front_end/gridworld/gridworld.hpp"

#include <memory>
#include <sstream>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::gridworld {
namespace {

struct Layout {
  std::vector<std::string> rows;
  std::vector<int> cell_of;  // per (row, column): cell index or -1
  std::size_t width = 0;
  std::size_t cells = 0;
  int goal = -1;

  int at(long r, long c) const {
    if (r < 0 || c < 0 || r >= static_cast<long>(rows.size()) || c >= static_cast<long>(width))
      return -1;
    return cell_of[static_cast<std::size_t>(r) * width + static_cast<std::size_t>(c)];
  }
};

Layout parse(std::string_view map) {
  Layout layout;
  std::istringstream in{std::string(map)};
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) layout.rows.push_back(line);
  if (layout.rows.empty()) throw Error("gridworld map: the map is empty");
  layout.width = layout.rows.front().size();
  for (std::size_t r = 0; r < layout.rows.size(); ++r) {
    const std::string& row = layout.rows[r];
    if (row.size() != layout.width)
      throw Error("gridworld map: row " + std::to_string(r + 1) + " has " +
                  std::to_string(row.size()) + " characters, expected " +
                  std::to_string(layout.width));
    for (std::size_t c = 0; c < row.size(); ++c) {
      const char ch = row[c];
      if (ch == '#') {
        layout.cell_of.push_back(-1);
        continue;
      }
      if (ch != '.' && ch != 'G')
        throw Error("gridworld map: row " + std::to_string(r + 1) + ", column " +
                    std::to_string(c + 1) + ": unexpected '" + std::string(1, ch) +
                    "' (expected '#', '.' or 'G')");
      if (ch == 'G') {
        if (layout.goal >= 0) throw Error("gridworld map: more than one goal 'G'");
        layout.goal = static_cast<int>(layout.cells);
      }
      layout.cell_of.push_back(static_cast<int>(layout.cells++));
    }
  }
  if (layout.goal < 0) throw Error("gridworld map: no goal 'G'");
  return layout;
}

}  // namespace

std::vector<Move> compass_moves() {
  return {{"north", 0, -1}, {"east", 1, 0}, {"south", 0, 1}, {"west", -1, 0}};
}

std::vector<Move> ten_moves() {
  return {{"north", 0, -1},     {"northeast", 1, -1}, {"east", 1, 0},  {"southeast", 1, 1},
          {"south", 0, 1},      {"southwest", -1, 1}, {"west", -1, 0}, {"northwest", -1, -1},
          {"jumpNorth", 0, -2}, {"jumpSouth", 0, 2}};
}

std::string_view default_map() {
  // 20 x 10 cells, 16 walls: 184 free cells.
  return "..........#.........\n"
         "..........#.......G.\n"
         "..........#.........\n"
         "..........#.........\n"
         "..........#.........\n"
         "########..#.........\n"
         "..........#.........\n"
         "..........#.........\n"
         "....................\n"
         "....................\n";
}

model::TabularRmdp make_gridworld(const GridworldSpec& spec) {
  const Layout layout = parse(spec.map);
  if (spec.moves.empty()) throw Error("gridworld: at least one move is needed");
  if (!(spec.slip >= 0.0 && spec.slip < 1.0)) throw Error("gridworld: slip must be in [0, 1)");

  auto vocabulary = std::make_shared<model::Vocabulary>();
  const TypeId cell = vocabulary->add_type("cell");
  const TypeId direction = vocabulary->add_type("direction");
  for (std::size_t i = 0; i < layout.cells; ++i)
    vocabulary->add_constant(std::string("c").append(std::to_string(i + 1)), cell);
  std::vector<ConstantId> move_constant;
  for (const Move& m : spec.moves)
    move_constant.push_back(vocabulary->add_constant(m.name, direction));
  const PredicateId at = vocabulary->add_predicate("at", model::PredicateKind::state, {cell});
  const PredicateId move =
      vocabulary->add_predicate("move", model::PredicateKind::action, {direction});
  auto states = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state);
  auto actions = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action);

  model::TabularRmdpBuilder builder(states, actions);
  std::vector<StateId> start;
  for (std::size_t i = 0; i < layout.cells; ++i) {
    const bool goal = static_cast<int>(i) == layout.goal;
    const AtomId atom = states->id(
        {at, {vocabulary->find_constant(std::string("c").append(std::to_string(i + 1))).value()}});
    builder.add_state(model::StateDescription{atom}, goal ? spec.goal_reward : 0.0, goal);
    if (!goal) start.push_back(static_cast<StateId>(i));
  }
  for (std::size_t m = 0; m < spec.moves.size(); ++m)
    builder.add_action(actions->id({move, {move_constant[m]}}));
  for (std::size_t r = 0; r < layout.rows.size(); ++r)
    for (std::size_t c = 0; c < layout.width; ++c) {
      const int from = layout.at(static_cast<long>(r), static_cast<long>(c));
      if (from < 0 || from == layout.goal) continue;
      for (std::size_t m = 0; m < spec.moves.size(); ++m) {
        const int to = layout.at(static_cast<long>(r) + spec.moves[m].dy,
                                 static_cast<long>(c) + spec.moves[m].dx);
        if (to < 0) continue;
        const auto s = static_cast<StateId>(from);
        const auto a = static_cast<ActionId>(m);
        builder.add_transition(s, a, static_cast<StateId>(to), 1.0 - spec.slip);
        if (spec.slip > 0.0) builder.add_transition(s, a, s, spec.slip);
      }
    }
  builder.set_initial_uniform(start);
  builder.set_discount(spec.discount);
  builder.set_horizon(spec.horizon);
  return builder.build();
}

GridworldSpec default_gridworld_spec(double slip) {
  GridworldSpec spec;
  spec.map = std::string(default_map());
  spec.moves = ten_moves();
  spec.slip = slip;
  return spec;
}

model::TabularRmdp make_default_gridworld(double slip) {
  return make_gridworld(default_gridworld_spec(slip));
}

std::string render(const GridworldSpec& spec, const std::vector<std::string>& cell_glyphs) {
  const Layout layout = parse(spec.map);
  std::string out;
  for (std::size_t r = 0; r < layout.rows.size(); ++r) {
    for (std::size_t c = 0; c < layout.width; ++c) {
      const int cell = layout.at(static_cast<long>(r), static_cast<long>(c));
      out += cell < 0 ? std::string("#") : cell_glyphs.at(static_cast<std::size_t>(cell));
    }
    out += '\n';
  }
  return out;
}

}  // namespace rmdp::gridworld
