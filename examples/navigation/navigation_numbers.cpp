#include "navigation_numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace navigation_claims {

const std::vector<std::string> criterion_ids{"all-claims", "abstract-states", "usage-split",
                                             "all-criteria"};

const std::vector<std::string> claim_ids{
    "abstract-faster",         "abstract-better-early", "passive-beats-active",
    "abstract-below-optimum",  "s2l-above-sarsa-early", "s2l-accumulates-more",
    "reuse-above-sarsa-early", "reuse-above-s2l-early", "concrete-dominates-late"};

namespace {

using rmdp::experiment::Estimate;

bool above(const Estimate& a, const Estimate& b) {
  return a.mean - a.ci95 > b.mean + b.ci95;
}

}  // namespace

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string percent(double share) {
  return std::isnan(share) ? "n/a" : fixed(100.0 * share, 1) + "%";
}

std::string pm(const rmdp::experiment::Estimate& e, int digits) {
  return fixed(e.mean, digits) + " ± " + fixed(e.ci95, digits);
}

// The paper's claims, each decided on our numbers (CI = 95% confidence half-width).
std::vector<Claim> decide_claims(const Numbers& x) {
  enum { C = 0, A = 1, P = 2 };     // values: concrete, abs_active, abs_passive
  enum { SA = 0, S2 = 1, RE = 2 };  // returns: sarsa, s2l, s2l_reuse
  const std::string early = std::to_string(x.early);
  auto settles_before = [&](std::size_t a, std::size_t b) {
    return x.settles[a] && (!x.settles[b] || *x.settles[a] < *x.settles[b]);
  };
  auto ep = [&](std::size_t i) {
    return x.settles[i] ? std::to_string(*x.settles[i]) : std::string("never");
  };
  std::vector<Claim> claims;
  claims.push_back({"abstract-faster",
                    "both abstract learners converge faster than the concrete one (Fig. 1)",
                    settles_before(A, C) && settles_before(P, C),
                    "episode from which V^pi stays >= 90% of its final value: concrete " + ep(C) +
                        ", active " + ep(A) + ", passive " + ep(P),
                    "settles at C " + ep(C) + ", A " + ep(A) + ", P " + ep(P)});
  claims.push_back({"abstract-better-early",
                    "both abstract learners perform better than the concrete one in the initial "
                    "episodes (Fig. 1)",
                    above(x.v_early[A], x.v_early[C]) && above(x.v_early[P], x.v_early[C]),
                    "mean V^pi over episodes 1-" + early + ": concrete " + pm(x.v_early[C], 4) +
                        ", active " + pm(x.v_early[A], 4) + ", passive " + pm(x.v_early[P], 4),
                    "V 1-" + early + ": C " + pm(x.v_early[C], 3) + ", A " + pm(x.v_early[A], 3) +
                        ", P " + pm(x.v_early[P], 3)});
  claims.push_back({"passive-beats-active",
                    "active abstraction is significantly worse than passive (Fig. 1)",
                    above(x.v_all[P], x.v_all[A]) && above(x.v_final[P], x.v_final[A]),
                    "mean V^pi over all episodes: passive " + pm(x.v_all[P], 4) + ", active " +
                        pm(x.v_all[A], 4) + "; final: passive " + pm(x.v_final[P], 4) +
                        ", active " + pm(x.v_final[A], 4),
                    "V all: P " + pm(x.v_all[P], 3) + ", A " + pm(x.v_all[A], 3) + "; final: P " +
                        pm(x.v_final[P], 3) + ", A " + pm(x.v_final[A], 3)});
  claims.push_back({"abstract-below-optimum",
                    "neither abstract learner reaches the optimal concrete policy (Fig. 1)",
                    x.v_final[A].mean + x.v_final[A].ci95 < x.v_star &&
                        x.v_final[P].mean + x.v_final[P].ci95 < x.v_star,
                    "final V^pi: active " + pm(x.v_final[A], 4) + ", passive " +
                        pm(x.v_final[P], 4) + "; average V* " + fixed(x.v_star, 4) + "; concrete " +
                        pm(x.v_final[C], 4),
                    "final V: A " + pm(x.v_final[A], 3) + ", P " + pm(x.v_final[P], 3) + "; V* " +
                        fixed(x.v_star, 3)});
  claims.push_back(
      {"s2l-above-sarsa-early", "S2L-RL improves over Sarsa(λ) in the initial episodes (Fig. 3)",
       above(x.g_early[S2], x.g_early[SA]),
       "mean discounted return over episodes 1-" + early + ": S2L-RL " + pm(x.g_early[S2], 4) +
           ", Sarsa(λ) " + pm(x.g_early[SA], 4),
       "G 1-" + early + ": S2L " + pm(x.g_early[S2], 3) + ", Sarsa " + pm(x.g_early[SA], 3)});
  claims.push_back({"s2l-accumulates-more",
                    "S2L-RL accumulates more reward during the whole learning (Sec. 5.2)",
                    above(x.g_cum[S2], x.g_cum[SA]),
                    "cumulative discounted return after " + std::to_string(x.episodes) +
                        " episodes: S2L-RL " + pm(x.g_cum[S2], 2) + ", Sarsa(λ) " +
                        pm(x.g_cum[SA], 2),
                    "sum G: S2L " + pm(x.g_cum[S2], 1) + ", Sarsa " + pm(x.g_cum[SA], 1)});
  claims.push_back(
      {"reuse-above-sarsa-early",
       "S2L-RL with reuse is above Sarsa(λ) in the initial episodes (Fig. 3)",
       above(x.g_early[RE], x.g_early[SA]),
       "mean discounted return over episodes 1-" + early + ": with reuse " + pm(x.g_early[RE], 4) +
           ", Sarsa(λ) " + pm(x.g_early[SA], 4),
       "G 1-" + early + ": reuse " + pm(x.g_early[RE], 3) + ", Sarsa " + pm(x.g_early[SA], 3)});
  claims.push_back(
      {"reuse-above-s2l-early",
       "with reuse the performance is even better: past policies guide the agent in the very "
       "beginning (Fig. 3)",
       above(x.g_very_early[RE], x.g_very_early[S2]),
       "mean discounted return with / without reuse: episodes 1-" + std::to_string(x.very_early) +
           " " + pm(x.g_very_early[RE], 4) + " / " + pm(x.g_very_early[S2], 4) + "; episodes 1-" +
           early + " " + pm(x.g_early[RE], 4) + " / " + pm(x.g_early[S2], 4) + "; all episodes " +
           pm(x.g_all[RE], 4) + " / " + pm(x.g_all[S2], 4),
       "G 1-" + std::to_string(x.very_early) + ": reuse " + pm(x.g_very_early[RE], 3) + ", S2L " +
           pm(x.g_very_early[S2], 3)});
  // "The contribution of past and abstract policies is concentrated in the first 200 episodes
  // and thereafter the concrete policy assumes the actions": read as more than half of the
  // non-concrete episodes fall in the first 200, and >= 90% of the later ones follow pi_c.
  const double late_concrete = x.share_late[0][0];
  const double other_all = 1.0 - x.share_all[0][0];
  const double other_early = 1.0 - x.share_early[0][0];
  const double fraction_early =
      other_all > 0.0 ? other_early * static_cast<double>(std::min(usage_split, x.episodes)) /
                            (other_all * static_cast<double>(x.episodes))
                      : 1.0;
  claims.push_back(
      {"concrete-dominates-late",
       "past and abstract policies are used mostly in the first 200 episodes, then the concrete "
       "one (Fig. 4)",
       !std::isnan(late_concrete) && late_concrete >= 0.9 && fraction_early > 0.5,
       "S2L-RL with reuse: concrete share after episode " + std::to_string(usage_split) + " " +
           percent(late_concrete) +
           "; share of the abstract+past episodes that fall in episodes 1-" +
           std::to_string(usage_split) + ": " + percent(fraction_early),
       "concrete after " + std::to_string(usage_split) + " " + percent(late_concrete) +
           ", others in 1-" + std::to_string(usage_split) + " " + percent(fraction_early)});
  return claims;
}

std::vector<Claim> decide_criteria(
    const Numbers& x, const std::vector<Claim>& claims,
    const std::vector<std::pair<std::string, std::size_t>>& abstract_states) {
  std::vector<Claim> out;
  const auto holding = static_cast<std::size_t>(
      std::count_if(claims.begin(), claims.end(), [](const Claim& c) { return c.holds; }));
  std::string failing;
  for (const Claim& c : claims)
    if (!c.holds) failing += (failing.empty() ? "" : ", ") + c.id;
  const std::string count = std::to_string(holding) + "/" + std::to_string(claims.size());
  out.push_back({"all-claims", "every claim of the paper holds", holding == claims.size(),
                 count + " claims hold" + (failing.empty() ? "" : "; failing: " + failing), count});
  const std::string range =
      std::to_string(paper_abstract_states_min) + "-" + std::to_string(paper_abstract_states_max);
  std::string sizes, outside;
  for (const auto& [goal, n] : abstract_states) {
    sizes += (sizes.empty() ? "" : " ") + std::to_string(n);
    if (n < paper_abstract_states_min || n > paper_abstract_states_max)
      outside += (outside.empty() ? "" : ", ") + goal;
  }
  out.push_back({"abstract-states", "|S_ab| within the paper's " + range + " on every goal",
                 outside.empty(),
                 "|S_ab| per goal: " + sizes +
                     (outside.empty() ? "" : "; outside " + range + ": goal " + outside),
                 sizes});
  // The paper's order: concrete, past, abstract; ours (share_all): concrete, abstract, past.
  const std::array<double, 3> usage{x.share_all[0][0], x.share_all[0][2], x.share_all[0][1]};
  double deviation = 0.0;
  for (std::size_t k = 0; k < 3; ++k)
    deviation = std::max(deviation, std::fabs(usage[k] - paper_usage[k]));
  const std::string split = fixed(100.0 * usage[0], 1) + "/" + fixed(100.0 * usage[1], 1) + "/" +
                            fixed(100.0 * usage[2], 1);
  const std::string episodes = "1-" + std::to_string(x.episodes);
  out.push_back({"usage-split",
                 "S2L-RL with reuse follows concrete/past/abstract within " +
                     fixed(100.0 * usage_tolerance, 0) + " points of 86/10/4 (episodes " +
                     episodes + ")",
                 !std::isnan(deviation) && deviation <= usage_tolerance + 1e-12,
                 "usage over episodes " + episodes + ": " + split + "% (largest difference " +
                     fixed(100.0 * deviation, 1) + " points)",
                 split + "%"});
  const auto met_n = static_cast<std::size_t>(
      std::count_if(out.begin(), out.end(), [](const Claim& c) { return c.holds; }));
  std::string met;
  for (const Claim& c : out) met += (met.empty() ? "" : ", ") + c.id + (c.holds ? " yes" : " no");
  out.push_back({"all-criteria", "all of the above", met_n == out.size(), met,
                 std::to_string(met_n) + "/" + std::to_string(out.size()) + " met"});
  return out;
}

}  // namespace navigation_claims
