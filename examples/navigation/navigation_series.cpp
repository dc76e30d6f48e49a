#include "navigation_series.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <system_error>

namespace navigation_claims {

using rmdp::agents::EpisodeStatistics;
using rmdp::experiment::Estimate;
using rmdp::experiment::StoredRun;

// The per-run mean of series[i][from, to) (clipped), as an estimate over runs.
Estimate mean_over(const Series& series, std::size_t from, std::size_t to) {
  std::vector<double> means;
  for (const std::vector<double>& s : series) {
    const std::size_t hi = std::min(to, s.size());
    if (from >= hi) continue;
    means.push_back(std::accumulate(s.begin() + static_cast<std::ptrdiff_t>(from),
                                    s.begin() + static_cast<std::ptrdiff_t>(hi), 0.0) /
                    static_cast<double>(hi - from));
  }
  return rmdp::experiment::estimate(means);
}

Evaluated evaluated(const Runs& runs, double EpisodeStatistics::*field) {
  Evaluated out;
  for (const StoredRun* run : runs) {
    std::vector<std::size_t> episodes;
    std::vector<double> values;
    for (const EpisodeStatistics& e : run->episodes)
      if (!std::isnan(e.*field)) {
        episodes.push_back(e.episode + 1);
        values.push_back(e.*field);
      }
    if (out.values.empty())
      out.episodes = episodes;
    else if (episodes != out.episodes)
      throw std::runtime_error("runs were evaluated after different episodes");
    out.values.push_back(std::move(values));
  }
  return out;
}

Series cumulative(Series series) {
  for (std::vector<double>& s : series) std::partial_sum(s.begin(), s.end(), s.begin());
  return series;
}

// The first point (1-based episode) from which the mean curve stays at or above `fraction` of its
// final value: how fast a learner settles, independent of where it settles.
std::optional<std::size_t> settling_episode(const std::vector<std::size_t>& episodes,
                                            const std::vector<Estimate>& c, double fraction) {
  if (c.empty()) return std::nullopt;
  const double target = fraction * c.back().mean;
  std::optional<std::size_t> first;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c[k].mean >= target) {
      if (!first) first = episodes[k];
    } else {
      first.reset();
    }
  }
  return first;
}

// Shortest round-trip form, so that equal numbers give equal bytes; NaN as an empty field.
std::string num(double v) {
  if (std::isnan(v)) return {};
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (error != std::errc()) throw std::runtime_error("number formatting failed");
  return std::string(buffer, end);
}

nlohmann::json assignments_json(const rmdp::experiment::Assignments& pairs) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : pairs) j[name] = value;
  return j;
}

nlohmann::json estimate_json(const Estimate& e) {
  auto finite = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  return {{"n", e.n}, {"mean", finite(e.mean)}, {"sd", finite(e.sd)}, {"ci95", finite(e.ci95)}};
}

void CurveRows::add(const std::string& agent, const std::string& quantity, std::size_t window,
                    const std::vector<std::size_t>& episodes, const std::vector<Estimate>& c) {
  for (std::size_t k = 0; k < c.size(); ++k)
    text << agent << ',' << quantity << ',' << window << ',' << episodes[k] << ',' << c[k].n << ','
         << num(c[k].mean) << ',' << num(c[k].ci95) << '\n';
}

}  // namespace navigation_claims
