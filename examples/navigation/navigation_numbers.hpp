#pragma once
// The numbers the paper's claims are decided on, and the claims themselves (docs/reproduction.md,
// "The paper's claims"): a difference counts only when the 95% confidence intervals do not overlap.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/5_applications/experiment/statistics.hpp"

namespace navigation_claims {

// The "first episodes" over which early performance is compared (the paper's claims are about
// "the initial portion of the learning process" and "the first 200 episodes").
inline constexpr std::size_t early_episodes = 100;
// "The very beginning of the learning process", where past policies are said to guide the agent.
inline constexpr std::size_t very_early_episodes = 10;
inline constexpr std::size_t usage_split = 200;

/// The claims' ids, as --require names them.
extern const std::vector<std::string> claim_ids;

struct Claim {
  std::string id;
  std::string paper;  ///< what the paper says
  bool holds = false;
  std::string evidence;
  std::string figures;  ///< the deciding numbers, short (for tables side by side)
};

/// The search for a variant on which the paper's results hold together: all claims, the paper's
/// range of |S_ab| on every goal, and its policy usage of S2L-RL with reuse over all episodes
/// (concrete / past / abstract) within `usage_tolerance` of each share.
inline constexpr std::size_t paper_abstract_states_min = 23, paper_abstract_states_max = 32;
inline constexpr std::array<double, 3> paper_usage{0.86, 0.10, 0.04};
inline constexpr double usage_tolerance = 0.10;

/// The criteria's ids, in decide_criteria's order.
extern const std::vector<std::string> criterion_ids;

/// What the report's sections compute and the claims compare.
struct Numbers {
  std::size_t episodes = 0, early = 0, very_early = 0;
  double v_star = 0.0;  ///< V* averaged over the tasks
  /// V^pi over the first `early` episodes, all, at the end: concrete, abs_active, abs_passive.
  std::array<rmdp::experiment::Estimate, 3> v_early, v_all, v_final;
  /// The episode from which each V^pi curve stays >= 90% of its final value.
  std::array<std::optional<std::size_t>, 3> settles;
  /// Discounted return: sarsa, s2l, s2l_reuse.
  std::array<rmdp::experiment::Estimate, 3> g_very_early, g_early, g_all, g_cum;
  /// Policy usage shares [agent: s2l_reuse, s2l][kind: concrete, abstract, past].
  std::array<std::array<double, 3>, 2> share_all{}, share_early{}, share_late{};
};

/// The nine claims, in claim_ids' order.
std::vector<Claim> decide_claims(const Numbers& x);

/// The search criteria on the claims and |S_ab| of each goal ("goal", count), in criterion_ids'
/// order; the last is "all-criteria".
std::vector<Claim> decide_criteria(
    const Numbers& x, const std::vector<Claim>& claims,
    const std::vector<std::pair<std::string, std::size_t>>& abstract_states);

/// `v` with `digits` decimals; "n/a" for NaN.
std::string fixed(double v, int digits);
/// A share in percent with one decimal ("n/a" for NaN).
std::string percent(double share);
/// "mean ± ci95".
std::string pm(const rmdp::experiment::Estimate& e, int digits);

}  // namespace navigation_claims
