#pragma once
// sample_argmax and GreedyPolicy::sample, inline because every learning step chooses its action
// through them. greedy_policy.hpp includes this after its declarations; include that header, not
// this one.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"

namespace rmdp::learn {

namespace detail {
/// sample_argmax's general path: a compare-and-branch-free scan (any number of actions).
inline ActionId sample_argmax_scan(const double* values, std::span<const ActionId> allowed,
                                   Rng& rng) {
  const ActionId* a = allowed.data();
  const std::size_t n = allowed.size();
  double best = values[a[0]];
  for (std::size_t i = 1; i < n; ++i) best = std::max(best, values[a[i]]);
  std::size_t ties = 0, first = 0;
  for (std::size_t i = n; i-- > 0;) {
    const bool tie = values[a[i]] == best;
    ties += tie;
    first = tie ? i : first;
  }
  if (ties <= 1) return a[first];  // ties == 0 only if values[a[0]] is NaN: a[0], as a scan would
  std::size_t pick = uniform_index(rng, ties);
  for (std::size_t i = first;; ++i)
    if (values[a[i]] == best && pick-- == 0) return a[i];
}
}  // namespace detail

/// Up to 64 actions (SSE2): the values are gathered two by two into registers once; the maximum
/// is a maxpd per pair (each lane computes max(v, m) as the scalar scan's std::max does, and both
/// lanes start from values[a[0]], so NaN is handled exactly as by the scan); the tied actions are
/// one bit mask (cmpeqpd, movmskpd): their number is its popcount, the first its lowest bit. Same
/// result and draws as the scan, with no data-dependent branch before the (rare) tie break.
[[gnu::always_inline]] inline ActionId sample_argmax(const double* values,
                                                     std::span<const ActionId> allowed, Rng& rng) {
#if defined(__SSE2__)
  const ActionId* a = allowed.data();
  const std::size_t n = allowed.size();
  if (n <= 64) [[likely]] {
    __m128d pairs[32];
    const std::size_t full = n / 2;
    __m128d m = _mm_set1_pd(values[a[0]]);
    for (std::size_t j = 0; j < full; ++j) {
      pairs[j] = _mm_loadh_pd(_mm_load_sd(values + a[2 * j]), values + a[2 * j + 1]);
      m = _mm_max_pd(pairs[j], m);
    }
    if (n & 1) {  // the last action in both lanes; its second bit is masked off below
      pairs[full] = _mm_set1_pd(values[a[n - 1]]);
      m = _mm_max_pd(pairs[full], m);
    }
    const __m128d best = _mm_max_sd(_mm_unpackhi_pd(m, m), m);  // lane 0: max(m1, m0)
    const __m128d best2 = _mm_unpacklo_pd(best, best);
    std::uint64_t tied = 0;
    for (std::size_t j = (n + 1) / 2; j-- > 0;)
      tied = tied << 2 | static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(pairs[j], best2)));
    if (n < 64) tied &= (std::uint64_t{1} << n) - 1;
    if ((tied & (tied - 1)) == 0)
      return a[tied == 0 ? 0 : std::countr_zero(tied)];  // 0: NaN at a[0]
    std::size_t pick = uniform_index(rng, static_cast<std::size_t>(std::popcount(tied)));
    for (; pick > 0; --pick) tied &= tied - 1;
    return a[std::countr_zero(tied)];
  }
#endif
  return detail::sample_argmax_scan(values, allowed, rng);
}

[[gnu::always_inline]] inline ActionId GreedyPolicy::sample(StateId s,
                                                            std::span<const ActionId> allowed,
                                                            Rng& rng) const {
  return sample_argmax(q_->row(s), allowed, rng);
}

}  // namespace rmdp::learn
