#include "navigation_numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace navigation_claims {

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
                        ", active " + ep(A) + ", passive " + ep(P)});
  claims.push_back({"abstract-better-early",
                    "both abstract learners perform better than the concrete one in the initial "
                    "episodes (Fig. 1)",
                    above(x.v_early[A], x.v_early[C]) && above(x.v_early[P], x.v_early[C]),
                    "mean V^pi over episodes 1-" + early + ": concrete " + pm(x.v_early[C], 4) +
                        ", active " + pm(x.v_early[A], 4) + ", passive " + pm(x.v_early[P], 4)});
  claims.push_back({"passive-beats-active",
                    "active abstraction is significantly worse than passive (Fig. 1)",
                    above(x.v_all[P], x.v_all[A]) && above(x.v_final[P], x.v_final[A]),
                    "mean V^pi over all episodes: passive " + pm(x.v_all[P], 4) + ", active " +
                        pm(x.v_all[A], 4) + "; final: passive " + pm(x.v_final[P], 4) +
                        ", active " + pm(x.v_final[A], 4)});
  claims.push_back({"abstract-below-optimum",
                    "neither abstract learner reaches the optimal concrete policy (Fig. 1)",
                    x.v_final[A].mean + x.v_final[A].ci95 < x.v_star &&
                        x.v_final[P].mean + x.v_final[P].ci95 < x.v_star,
                    "final V^pi: active " + pm(x.v_final[A], 4) + ", passive " +
                        pm(x.v_final[P], 4) + "; average V* " + fixed(x.v_star, 4) + "; concrete " +
                        pm(x.v_final[C], 4)});
  claims.push_back({"s2l-above-sarsa-early",
                    "S2L-RL improves over Sarsa(λ) in the initial episodes (Fig. 3)",
                    above(x.g_early[S2], x.g_early[SA]),
                    "mean discounted return over episodes 1-" + early + ": S2L-RL " +
                        pm(x.g_early[S2], 4) + ", Sarsa(λ) " + pm(x.g_early[SA], 4)});
  claims.push_back({"s2l-accumulates-more",
                    "S2L-RL accumulates more reward during the whole learning (Sec. 5.2)",
                    above(x.g_cum[S2], x.g_cum[SA]),
                    "cumulative discounted return after " + std::to_string(x.episodes) +
                        " episodes: S2L-RL " + pm(x.g_cum[S2], 2) + ", Sarsa(λ) " +
                        pm(x.g_cum[SA], 2)});
  claims.push_back({"reuse-above-sarsa-early",
                    "S2L-RL with reuse is above Sarsa(λ) in the initial episodes (Fig. 3)",
                    above(x.g_early[RE], x.g_early[SA]),
                    "mean discounted return over episodes 1-" + early + ": with reuse " +
                        pm(x.g_early[RE], 4) + ", Sarsa(λ) " + pm(x.g_early[SA], 4)});
  claims.push_back(
      {"reuse-above-s2l-early",
       "with reuse the performance is even better: past policies guide the agent in the very "
       "beginning (Fig. 3)",
       above(x.g_very_early[RE], x.g_very_early[S2]),
       "mean discounted return with / without reuse: episodes 1-" + std::to_string(x.very_early) +
           " " + pm(x.g_very_early[RE], 4) + " / " + pm(x.g_very_early[S2], 4) + "; episodes 1-" +
           early + " " + pm(x.g_early[RE], 4) + " / " + pm(x.g_early[S2], 4) + "; all episodes " +
           pm(x.g_all[RE], 4) + " / " + pm(x.g_all[S2], 4)});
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
           fixed(100.0 * late_concrete, 1) +
           "%; share of the abstract+past episodes that fall in episodes 1-" +
           std::to_string(usage_split) + ": " + fixed(100.0 * fraction_early, 1) + "%"});
  return claims;
}

}  // namespace navigation_claims
