#pragma once
// Per-episode measures of a group of runs and their curves over runs: mean, sd and 95% CI per
// episode, each run's series first smoothed over a window (docs/experiments.md, "The report").

#include <cstddef>
#include <iosfwd>
#include <vector>

#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/statistics.hpp"

namespace rmdp::experiment {

/// What is measured per episode, in the report's order.
enum class Measure {
  discounted_return,
  total_return,  ///< "return": the undiscounted sum of rewards
  steps,
  goal,  ///< 1 when the episode reached the goal, else 0
  cumulative_discounted_return,
  concrete_value,   ///< V of the greedy concrete policy, where evaluated
  abstract_value,   ///< V of the greedy grounded abstract policy, where evaluated
  policy_concrete,  ///< S2L-RL: 1 when the episode followed the concrete policy
  policy_abstract,  ///< S2L-RL: ... the abstract policy
  policy_past,      ///< S2L-RL: ... any past policy
};

/// The measure's name as curves.csv writes it ("discounted_return", "return", ...).
const char* to_string(Measure measure);

/// Whether curves of the measure are smoothed (the noisy per-episode ones); the others have
/// window 1 only.
bool is_smoothed(Measure measure);

/// The measures a group has: the values only where some run was evaluated, the policy shares
/// only for S2L-RL.
std::vector<Measure> measures_of(const RunGroup& group);

/// One number per run at each of `episodes` (0-based); NaN where a run has none.
struct MeasureSeries {
  std::vector<std::size_t> episodes;
  std::vector<std::vector<double>> values;  ///< runs x episodes
};

/// Every episode for the per-episode measures; for the values, the episodes in which some run
/// was evaluated.
MeasureSeries measure_series(const RunGroup& group, Measure measure);

struct Curve {
  const RunGroup* group = nullptr;
  Measure measure = Measure::discounted_return;
  std::size_t window = 1;
  std::vector<std::size_t> episodes;  ///< 0-based
  std::vector<Estimate> points;       ///< per episode
};

/// The curves of every group and measure: window 1, and each of `windows` (sorted, distinct,
/// each at least 2) for the smoothed measures.
std::vector<Curve> all_curves(const std::vector<RunGroup>& groups,
                              const std::vector<std::size_t>& windows);

/// curves.csv: "domain,task,task.<parameter>...,part,algorithm,param.<swept>...,measure,window,
/// episode,n,mean,sd,ci95", task being the index or "all". Undefined numbers are empty fields.
void write_curves_csv(std::ostream& out, const StoredStudy& study,
                      const std::vector<Curve>& curves);

}  // namespace rmdp::experiment
