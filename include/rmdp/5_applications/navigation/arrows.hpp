#pragma once
// Policies of a navigation task as one direction per map cell, for the pictures of render.hpp: a
// policy over ground actions (the optimal one, or a greedy abstract policy grounded as the
// learners ground it) and the arrow it draws in each cell.

#include <optional>
#include <span>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"

namespace rmdp::navigation {

/// A stochastic policy of a model: for each state s, the probability of each allowed action,
/// aligned with model.allowed_actions(s) (empty for goal states). What arrows_of() reads.
struct GroundPolicy {
  std::vector<std::vector<double>> probabilities;  ///< per StateId, per k-th allowed action
};

/// The deterministic policy that takes result.policy[s] (value iteration's greedy optimal action)
/// in every non-goal state. Throws std::invalid_argument when result does not fit the model.
GroundPolicy optimal_policy(const model::TabularRmdp& model,
                            const eval::ValueIterationResult& result);

/// Any policy given as a distribution over the model's pairs (eval::PairDistribution, e.g.
/// agents::greedy_distribution of a learned Q).
GroundPolicy ground_policy(const model::TabularRmdp& model, const eval::PairDistribution& pi);

/// The greedy abstract policy of `past` grounded in every non-goal state s (Sections 3.2 and 5.1):
/// alpha uniform over past.greedy(sigma(s)), then a uniform over A_alpha ∩ A^s, or over A^s when
/// that is empty; uniform over A^s when the policy does not know sigma(s) (the learners' rule).
GroundPolicy grounded_abstract_policy(const abstraction::Abstraction& abstraction,
                                      const agents::PastPolicy& past);

/// What a cell's picture shows.
enum class Direction { none, north, east, south, west, goal };

/// One Direction per cell of a map, cell n at index n - 1.
struct CellArrows {
  std::vector<Direction> direction;
  Direction at(int number) const { return direction.at(static_cast<std::size_t>(number - 1)); }
};

/// The arrow of each cell under `policy`: goal for a cell whose state is a goal; otherwise the
/// direction of the most probable next cell, P(n' | s) = sum_k pi(a_k | s) T(s, a_k, s'), over the
/// model's outcomes. Ties are broken north, east, south, west; a most probable next cell that is
/// the cell itself or not one of its 4-neighbours, a cell no state stands on, and a state without
/// probability mass give none. `cells` is cells_of_states(model, map).
/// Throws std::invalid_argument when policy or cells do not fit the model.
CellArrows arrows_of(const GridMap& map, const model::TabularRmdp& model,
                     std::span<const int> cells, const GroundPolicy& policy);

/// The cell that `direction` points to from cell n, or nothing (none, goal, or a wall there).
std::optional<int> neighbour_in(const GridMap& map, int number, Direction direction);

}  // namespace rmdp::navigation
