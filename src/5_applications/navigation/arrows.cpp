#include "rmdp/5_applications/navigation/arrows.hpp"

#include "rmdp/4_learning/agents/evaluation.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

namespace rmdp::navigation {

GroundPolicy optimal_policy(const model::TabularRmdp& model,
                            const eval::ValueIterationResult& result) {
  if (result.policy.size() != model.num_states())
    throw std::invalid_argument("optimal_policy: the value-iteration result has " +
                                std::to_string(result.policy.size()) + " states, the model " +
                                std::to_string(model.num_states()));
  GroundPolicy policy;
  policy.probabilities.resize(model.num_states());
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const auto allowed = model.allowed_actions(s);
    const auto it = std::find(allowed.begin(), allowed.end(), result.policy[s]);
    if (it == allowed.end())
      throw std::invalid_argument("optimal_policy: the action of state " + std::to_string(s) +
                                  " is not allowed in it");
    policy.probabilities[s].assign(allowed.size(), 0.0);
    policy.probabilities[s][static_cast<std::size_t>(it - allowed.begin())] = 1.0;
  }
  return policy;
}

GroundPolicy ground_policy(const model::TabularRmdp& model, const eval::PairDistribution& pi) {
  if (pi.size() != model.num_pairs())
    throw std::invalid_argument("ground_policy: the distribution has " + std::to_string(pi.size()) +
                                " entries, the model " + std::to_string(model.num_pairs()) +
                                " pairs");
  GroundPolicy policy;
  policy.probabilities.resize(model.num_states());
  for (StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_terminal(s)) continue;
    const auto begin = pi.begin() + static_cast<std::ptrdiff_t>(model.pair_begin(s));
    policy.probabilities[s].assign(
        begin, begin + static_cast<std::ptrdiff_t>(model.allowed_actions(s).size()));
  }
  return policy;
}

GroundPolicy grounded_abstract_policy(const abstraction::Abstraction& abstraction,
                                      const agents::PastPolicy& past) {
  if (past.num_states() != abstraction.num_abstract_states())
    throw std::invalid_argument(
        "grounded_abstract_policy: the policy is bound to another abstraction");
  return ground_policy(abstraction.model(), agents::past_policy_distribution(abstraction, past));
}

std::optional<int> neighbour_in(const GridMap& map, int number, Direction direction) {
  const Cell& c = map.cell(number);
  switch (direction) {
    case Direction::north:
      return map.number_at(c.row - 1, c.col);
    case Direction::east:
      return map.number_at(c.row, c.col + 1);
    case Direction::south:
      return map.number_at(c.row + 1, c.col);
    case Direction::west:
      return map.number_at(c.row, c.col - 1);
    case Direction::none:
    case Direction::goal:
      return std::nullopt;
  }
  return std::nullopt;
}

CellArrows arrows_of(const GridMap& map, const model::TabularRmdp& model,
                     std::span<const int> cells, const GroundPolicy& policy) {
  if (cells.size() != model.num_states() || policy.probabilities.size() != model.num_states())
    throw std::invalid_argument(
        "arrows_of: cells and policy must have one entry per state of the model");
  CellArrows arrows;
  arrows.direction.assign(map.num_cells(), Direction::none);
  static constexpr Direction order[] = {Direction::north, Direction::east, Direction::south,
                                        Direction::west};
  for (StateId s = 0; s < model.num_states(); ++s) {
    const int cell = cells[s];
    if (model.is_goal(s)) {
      arrows.direction.at(static_cast<std::size_t>(cell - 1)) = Direction::goal;
      continue;
    }
    if (model.is_terminal(s)) continue;  // no action: no arrow
    const auto allowed = model.allowed_actions(s);
    const std::vector<double>& p = policy.probabilities[s];
    if (p.size() != allowed.size())
      throw std::invalid_argument("arrows_of: the policy of state " + std::to_string(s) + " has " +
                                  std::to_string(p.size()) + " probabilities for " +
                                  std::to_string(allowed.size()) + " allowed actions");
    // P(next cell | s): the cells, not the states, since only they are drawn.
    std::map<int, double> next;
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      if (p[k] <= 0.0) continue;
      for (const model::Outcome& o : model.outcomes(model.pair_begin(s) + k))
        next[cells[o.state]] += p[k] * o.probability;
    }
    if (next.empty()) continue;
    // The neighbours first in N, E, S, W order, so that a tie goes to the earlier one and a move
    // that is as likely as staying (a slip of 50%) is drawn.
    Direction best = Direction::none;
    double best_p = 0.0;
    for (const Direction d : order) {
      const auto n = neighbour_in(map, cell, d);
      if (!n) continue;
      const auto it = next.find(*n);
      if (it != next.end() && it->second > best_p + 1e-12) best = d, best_p = it->second;
    }
    for (const auto& [n, q] : next)
      if (q > best_p + 1e-12)
        best = Direction::none, best_p = q;  // staying, or a jump the map cannot draw
    arrows.direction.at(static_cast<std::size_t>(cell - 1)) = best;
  }
  return arrows;
}

}  // namespace rmdp::navigation
