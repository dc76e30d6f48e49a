#pragma once
// The per-run series the navigation analysis is computed from, and the estimates over runs of
// their means (rmdp::experiment's statistics: mean and Student's t 95% confidence half-width).

#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/5_applications/experiment/statistics.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace navigation_claims {

using Runs = std::vector<const rmdp::experiment::StoredRun*>;
using Series = std::vector<std::vector<double>>;

/// The per-run mean of series[i][from, to) (clipped), as an estimate over runs.
rmdp::experiment::Estimate mean_over(const Series& series, std::size_t from, std::size_t to);

/// One number per episode per run.
template <typename F>
Series per_episode(const Runs& runs, F&& value) {
  Series out;
  out.reserve(runs.size());
  for (const rmdp::experiment::StoredRun* run : runs) {
    std::vector<double> s;
    s.reserve(run->episodes.size());
    for (const rmdp::agents::EpisodeStatistics& e : run->episodes) s.push_back(value(e));
    out.push_back(std::move(s));
  }
  return out;
}

/// The evaluated episodes (1-based) and, per run, the values there. Every run has the same
/// schedule; a run that disagrees is an error in the study.
struct Evaluated {
  std::vector<std::size_t> episodes;
  Series values;
};

Evaluated evaluated(const Runs& runs, double rmdp::agents::EpisodeStatistics::*field);

/// The running sum of each run's series.
Series cumulative(Series series);

/// The first point (1-based episode) from which the mean curve stays at or above `fraction` of
/// its final value: how fast a learner settles, independent of where it settles.
std::optional<std::size_t> settling_episode(const std::vector<std::size_t>& episodes,
                                            const std::vector<rmdp::experiment::Estimate>& c,
                                            double fraction);

/// Shortest round-trip form, so that equal numbers give equal bytes; NaN as an empty field.
std::string num(double v);

nlohmann::json assignments_json(const rmdp::experiment::Assignments& pairs);
nlohmann::json estimate_json(const rmdp::experiment::Estimate& e);

// The tidy curve files: one row per agent x quantity x window x episode.
struct CurveRows {
  std::ostringstream text;
  CurveRows() { text << "agent,quantity,window,episode,n,mean,ci95\n"; }
  void add(const std::string& agent, const std::string& quantity, std::size_t window,
           const std::vector<std::size_t>& episodes,
           const std::vector<rmdp::experiment::Estimate>& c);
};

}  // namespace navigation_claims
