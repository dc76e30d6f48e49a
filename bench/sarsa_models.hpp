#pragma once
// The models rmdp_sarsa_bench learns: the default gridworld, the navigation domain (compiled from
// domains/navigation.rmdp through rmdp::domain) with its own allowed actions and with every ground
// action allowed, and open grids of a given number of cells.

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"

namespace rmdp::bench {

struct SarsaModel {
  std::string name;
  std::string description;
  model::TabularRmdp model;
};

/// The navigation domain compiled for the goal cell `goal`.
inline model::TabularRmdp navigation_model(const std::string& domain_file,
                                           const std::string& goal) {
  const domain::TaskAssignment task{{"goal", goal}};
  return domain::compile(domain::load_domain(domain_file, task), task).model;
}

/// `model` with every action allowed in every state that is not terminal: an action outside A^s
/// becomes a self-loop of probability 1 (no transition reward; entering s again pays R(s), as
/// any step into s does). Terminal and goal states keep what they had.
inline model::TabularRmdp with_every_action(const model::TabularRmdp& model) {
  const model::TabularRmdpData& in = model.data();
  model::TabularRmdpData out = in;
  out.pair_offset.assign(1, 0);
  out.pair_action.clear();
  out.outcome_offset.assign(1, 0);
  out.outcome_state.clear();
  out.outcome_probability.clear();
  out.outcome_reward.clear();
  const bool rewards = model.has_transition_rewards();
  auto add_outcome = [&](StateId next, double probability, double reward) {
    out.outcome_state.push_back(next);
    out.outcome_probability.push_back(probability);
    if (rewards) out.outcome_reward.push_back(reward);
  };
  for (StateId s = 0; s < model.num_states(); ++s) {
    const auto allowed = model.allowed_actions(s);
    const bool keep = model.is_terminal(s);
    std::size_t k = 0;
    for (ActionId a = 0; a < model.num_actions(); ++a) {
      const bool listed = k < allowed.size() && allowed[k] == a;
      if (!listed && keep) continue;
      out.pair_action.push_back(a);
      if (listed) {
        const std::size_t pair = model.pair_begin(s) + k++;
        for (std::size_t o = in.outcome_offset[pair]; o < in.outcome_offset[pair + 1]; ++o)
          add_outcome(in.outcome_state[o], in.outcome_probability[o],
                      rewards ? in.outcome_reward[o] : 0.0);
      } else {
        add_outcome(s, 1.0, 0.0);
      }
      out.outcome_offset.push_back(out.outcome_state.size());
    }
    out.pair_offset.push_back(out.pair_action.size());
  }
  return model::TabularRmdp(std::move(out));
}

/// An open grid of about `cells` free cells (ceil(sqrt(cells)) columns, as many full rows as
/// needed), the ten moves of the default gridworld, the goal in the second row next to the right
/// edge (as in the default map), b0 uniform over the other cells, reward 1 on the goal.
inline model::TabularRmdp open_grid(std::size_t cells) {
  if (cells < 4) throw std::invalid_argument("open_grid: at least 4 cells");
  const auto width = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(cells))));
  const std::size_t height = (cells + width - 1) / width;
  std::string map;
  map.reserve((width + 1) * height);
  for (std::size_t r = 0; r < height; ++r) {
    std::string row(width, '.');
    if (r == 1 || (height == 1 && r == 0)) row[width - 2] = 'G';
    map += row;
    map += '\n';
  }
  gridworld::GridworldSpec spec;
  spec.map = std::move(map);
  spec.moves = gridworld::ten_moves();
  return gridworld::make_gridworld(spec);
}

/// The model named `name`: gridworld, navigation, navigation-all, or grid-N (N cells).
inline SarsaModel make_sarsa_model(const std::string& name, const std::string& navigation_file,
                                   const std::string& goal) {
  if (name == "gridworld")
    return {name, "the default 184-cell gridworld, 10 moves", gridworld::make_default_gridworld()};
  if (name == "navigation")
    return {name, "navigation, goal " + goal + ", its allowed actions",
            navigation_model(navigation_file, goal)};
  if (name == "navigation-all")
    return {name, "navigation, goal " + goal + ", every action allowed (others self-loops)",
            with_every_action(navigation_model(navigation_file, goal))};
  if (name.rfind("grid-", 0) == 0) {
    std::size_t used = 0;
    const std::string number = name.substr(5);
    const double cells = number.empty() ? 0.0 : std::stod(number, &used);
    if (used != number.size() || !(cells >= 4 && cells <= 1e8))
      throw std::invalid_argument("model " + name + ": grid-N needs a number of cells 4..1e8");
    SarsaModel m{name, "", open_grid(static_cast<std::size_t>(cells))};
    m.description = "open grid, " + std::to_string(m.model.num_states()) + " cells, 10 moves";
    return m;
  }
  throw std::invalid_argument("unknown model " + name +
                              " (gridworld, navigation, navigation-all, grid-N)");
}

}  // namespace rmdp::bench
