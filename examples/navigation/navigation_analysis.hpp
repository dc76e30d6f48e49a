#pragma once
// The navigation study's numbers: the curves of Figures 1, 3 and 4 as tidy CSV, report.txt,
// summary.json, and the paper's claims decided on them (docs/reproduction.md). Every estimate is
// rmdp::experiment's (statistics.hpp: mean and Student's t 95% confidence half-width over runs).

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "navigation_numbers.hpp"
#include "navigation_study.hpp"

namespace navigation_claims {

struct Analysis {
  std::string figure1, figure3, figure4;  ///< CSV: agent,quantity,window,episode,n,mean,ci95
  nlohmann::json summary;
  std::vector<Claim> claims;
  std::vector<Claim> criteria;  ///< the search criteria (decide_criteria)
  Numbers numbers;
  std::string report;
};

/// Everything but the figures. `window` is the centred moving average of the smoothed curves
/// (Figures 3 and 4); `command` is recorded in the report and the summary.
Analysis analyse(const NavigationStudy& study, std::size_t window, const std::string& command);

}  // namespace navigation_claims
