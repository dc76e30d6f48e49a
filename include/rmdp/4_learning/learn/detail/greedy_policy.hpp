#pragma once
// sample_argmax and GreedyPolicy::sample, inline because every learning step chooses its action
// through them. greedy_policy.hpp includes this after its declarations; include that header, not
// this one.

#include <algorithm>
#include <array>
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
/// The number of set bits, inline: without -mpopcnt std::popcount is a call into libgcc, and the
/// wide argmax counts one mask per 64 actions on every call.
inline std::size_t count_bits(std::uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555ULL;
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<std::size_t>((x * 0x0101010101010101ULL) >> 56);
}

/// The place of the k-th set bit of x, counting from 0; k is less than the number of set bits.
/// Broadword select, with no loop: the bytes' running counts of set bits give the byte, a table
/// the bit within it (a loop clearing k lowest bits would take up to 63 dependent steps).
inline unsigned select_bit(std::uint64_t x, std::size_t k) {
  static constexpr auto in_byte = [] {
    std::array<std::array<std::uint8_t, 8>, 256> table{};
    for (unsigned byte = 0; byte < 256; ++byte)
      for (unsigned bit = 0, seen = 0; bit < 8; ++bit)
        if (byte >> bit & 1) table[byte][seen++] = static_cast<std::uint8_t>(bit);
    return table;
  }();
  constexpr std::uint64_t ones = 0x0101010101010101ULL, highs = 0x8080808080808080ULL;
  std::uint64_t c = x - ((x >> 1) & 0x5555555555555555ULL);
  c = (c & 0x3333333333333333ULL) + ((c >> 2) & 0x3333333333333333ULL);
  c = (c + (c >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  const std::uint64_t running = c * ones;  // byte i: the set bits of bytes 0..i (at most 64)
  // A byte's high bit is set where its running count is at most k: 128 + k - count stays in the
  // byte (count <= 64), and is at least 128 exactly then.
  const std::uint64_t before = ((k * ones | highs) - running) & highs;
  const unsigned byte = static_cast<unsigned>(((before >> 7) * ones) >> 56);
  const std::size_t prior = static_cast<std::size_t>(((running << 8) >> (8 * byte)) & 0xFF);
  return 8 * byte + in_byte[(x >> (8 * byte)) & 0xFF][k - prior];
}

/// select_bit for a mask of at most four bits: the lowest set bit cleared k times, each time by
/// subtracting 0 or 1 (no loop, whose length would be the random pick).
inline unsigned select_bit_few(std::uint64_t x, std::size_t k) {
  x &= x - static_cast<std::uint64_t>(k > 0);
  x &= x - static_cast<std::uint64_t>(k > 1);
  x &= x - static_cast<std::uint64_t>(k > 2);
  return static_cast<unsigned>(std::countr_zero(x));
}

/// The place of a uniformly chosen set bit of a tie mask of at most four bits, several set: one
/// uniform_index over their number.
inline unsigned pick_tied_few(std::uint64_t tied, Rng& rng) {
  return select_bit_few(tied, uniform_index(rng, static_cast<std::size_t>(std::popcount(tied))));
}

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
#if defined(__SSE2__)
/// The maximising actions among a[0 .. n) for 1 <= n <= 4, as a bit mask (bit i for a[i]), as the
/// general path of sample_argmax computes them with two pairs and no loop, so that the size of A^s
/// (which varies from state to state) is no branch: a missing action's lane repeats a[0], which
/// leaves the maximum as it is (maxpd keeps m when a lane is not above it, and m starts at
/// values[a[0]]), and its tie bit is masked off. 0 only when values[a[0]] is NaN.
[[gnu::always_inline]] inline std::uint64_t tied_few(const double* values, const ActionId* a,
                                                     std::size_t n) {
  // The places are computed, not selected: a select between a[1] and a[0] would be compiled as a
  // branch (a[1] may lie past A^s), one that mispredicts as often as the size changes.
  const auto place = [n](std::size_t i) { return i & (0 - static_cast<std::size_t>(n > i)); };
  const __m128d p0 = _mm_loadh_pd(_mm_load_sd(values + a[0]), values + a[place(1)]);
  const __m128d p1 = _mm_loadh_pd(_mm_load_sd(values + a[place(2)]), values + a[place(3)]);
  const __m128d m = _mm_max_pd(p1, _mm_max_pd(p0, _mm_set1_pd(values[a[0]])));
  const __m128d best = _mm_max_sd(_mm_unpackhi_pd(m, m), m);
  const __m128d best2 = _mm_unpacklo_pd(best, best);
  const std::uint64_t tied = static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(p1, best2)))
                                 << 2 |
                             static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(p0, best2)));
  return tied & ((std::uint64_t{1} << n) - 1);
}

/// EpsilonGreedyPolicy::sample over 1 <= n <= 4 actions once its coin has said whether it
/// `explore`s: a[uniform_index(rng, n)] then, else sample_argmax's choice, with the same draws.
/// Both choices are computed and the exploring index is drawn by uniform_index_if, so that no
/// branch depends on the coin: on a small A^s a branch on it would mispredict on most of the
/// exploring steps. (The index comes from the generator alone, so computing it costs no time on
/// the chain from one step's action to the next.) The rare tie among greedy maxima still branches.
[[gnu::always_inline]] inline ActionId sample_epsilon_greedy_few(const double* values,
                                                                 std::span<const ActionId> allowed,
                                                                 bool explore, Rng& rng) {
  const ActionId* a = allowed.data();
  const std::size_t n = allowed.size();
  const std::size_t exploring = uniform_index_if(rng, n, explore);
  // explore as a mask the compiler cannot see through: it would otherwise branch on it.
  std::uint64_t exploring_mask = 0 - static_cast<std::uint64_t>(explore);
  __asm__("" : "+r"(exploring_mask));
  std::uint64_t tied = tied_few(values, a, n);
  if (((tied & (tied - 1)) & ~exploring_mask) != 0) [[unlikely]] {  // several maxima, greedy
    tied = std::uint64_t{1} << pick_tied_few(tied, rng);
  }
  const std::size_t greedy = tied == 0 ? 0 : static_cast<std::size_t>(std::countr_zero(tied));
  return a[greedy ^ ((greedy ^ exploring) & exploring_mask)];
}

/// Q(s, a[2j]) and Q(s, a[2j + 1]) in one register: one unaligned load when A^s is a run of
/// consecutive actions (`Contiguous`, e.g. every action allowed), else two gathered loads.
template <bool Contiguous>
inline __m128d argmax_pair(const double* values, const ActionId* a, std::size_t j) {
  if constexpr (Contiguous) return _mm_loadu_pd(values + a[0] + 2 * j);
  return _mm_loadh_pd(_mm_load_sd(values + a[2 * j]), values + a[2 * j + 1]);
}

/// The tied actions among a[64k .. 64k + 63] (block k = j0 / 32 of pairs j0 .. j0 + 31) as a
/// bit mask: bit i for a[2 j0 + i] equal to the maximum. `last` holds an odd n's last action in
/// both lanes; its second bit is never set. The shifts are by the pair's place, so the masks of
/// the pairs are independent and only their OR is a chain.
template <bool Contiguous>
[[gnu::always_inline]] inline std::uint64_t tied_block(const double* values, const ActionId* a,
                                                       std::size_t n, std::size_t j0, __m128d best2,
                                                       __m128d last) {
  const std::size_t full = n / 2, j1 = std::min(full, j0 + 32);
  std::uint64_t tied = 0;
  for (std::size_t j = j0; j < j1; ++j)
    tied |= static_cast<std::uint64_t>(
                _mm_movemask_pd(_mm_cmpeq_pd(argmax_pair<Contiguous>(values, a, j), best2)))
            << (2 * (j - j0));
  if ((n & 1) && full >= j0 && full < j0 + 32)
    tied |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(last, best2)) & 1)
            << (2 * (full - j0));
  return tied;
}

/// sample_argmax over more than 64 actions: the maximum by maxpd over pairs as below, in two
/// independent chains (each lane of each starts from values[a[0]] and keeps its value when a pair
/// is NaN, so NaN is handled as by the scan), then the tied actions as one 64-bit mask per block of
/// 64 actions (the total is the sum of their popcounts, the first the lowest bit of the first
/// non-empty block); a tie among several maxima takes the pick-th set bit of the masks
/// (select_bit). Same result and draws as the scan.
template <bool Contiguous>
[[gnu::always_inline]] inline ActionId sample_argmax_wide(const double* values,
                                                          std::span<const ActionId> allowed,
                                                          Rng& rng) {
  const ActionId* a = allowed.data();
  const std::size_t n = allowed.size(), full = n / 2, pairs = (n + 1) / 2;
  __m128d m0 = _mm_set1_pd(values[a[0]]), m1 = m0;
  std::size_t j = 0;
  for (; j + 1 < full; j += 2) {
    m0 = _mm_max_pd(argmax_pair<Contiguous>(values, a, j), m0);
    m1 = _mm_max_pd(argmax_pair<Contiguous>(values, a, j + 1), m1);
  }
  if (j < full) m0 = _mm_max_pd(argmax_pair<Contiguous>(values, a, j), m0);
  const __m128d last = _mm_set1_pd(values[a[n - 1]]);  // odd n: the last action in both lanes
  if (n & 1) m1 = _mm_max_pd(last, m1);
  const __m128d m = _mm_max_pd(m1, m0);
  const __m128d best = _mm_max_sd(_mm_unpackhi_pd(m, m), m);  // lane 0: max(m1, m0)
  const __m128d best2 = _mm_unpacklo_pd(best, best);
  // The masks of the first blocks are kept for the tie break; later ones are computed again.
  constexpr std::size_t kept = 4;
  std::uint64_t masks[kept];
  std::size_t ties = 0, first = 0, first_block = 0;
  bool found = false;
  for (std::size_t j0 = 0, k = 0; j0 < pairs; j0 += 32, ++k) {
    const std::uint64_t tied = tied_block<Contiguous>(values, a, n, j0, best2, last);
    if (k < kept) masks[k] = tied;
    ties += count_bits(tied);
    if (!found && tied != 0) {
      found = true;
      first = 2 * j0 + static_cast<std::size_t>(std::countr_zero(tied));
      first_block = k;
    }
  }
  if (ties <= 1) return a[first];  // ties == 0 only if values[a[0]] is NaN: a[0], as the scan
  std::size_t pick = uniform_index(rng, ties);
  for (std::size_t k = first_block;; ++k) {
    const std::uint64_t tied =
        k < kept ? masks[k] : tied_block<Contiguous>(values, a, n, 32 * k, best2, last);
    const std::size_t count = count_bits(tied);
    if (pick < count) return a[64 * k + select_bit(tied, pick)];
    pick -= count;
  }
}
#endif
}  // namespace detail

/// With SSE2, up to 64 actions: the values are gathered two by two into registers once; the maximum
/// is a maxpd per pair (each lane computes max(v, m) as the scalar scan's std::max does, and both
/// lanes start from values[a[0]], so NaN is handled exactly as by the scan); the tied actions are
/// one bit mask (cmpeqpd, movmskpd): their number is its popcount, the first its lowest bit. Same
/// result and draws as the scan, with no data-dependent branch before the (rare) tie break.
[[gnu::always_inline]] inline ActionId sample_argmax(const double* values,
                                                     std::span<const ActionId> allowed, Rng& rng) {
#if defined(__SSE2__)
  const ActionId* a = allowed.data();
  const std::size_t n = allowed.size();
  if (n <= 4) [[likely]] {
    std::uint64_t tied = detail::tied_few(values, a, n);
    if ((tied & (tied - 1)) == 0) return a[tied == 0 ? 0 : std::countr_zero(tied)];
    return a[detail::pick_tied_few(tied, rng)];
  }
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
    const std::size_t pick = uniform_index(rng, static_cast<std::size_t>(std::popcount(tied)));
    return a[detail::select_bit(tied, pick)];
  }
  // More actions (every ground action allowed, say): the same with one tie mask per 64 actions.
  if (a[n - 1] - a[0] == n - 1) return detail::sample_argmax_wide<true>(values, allowed, rng);
  return detail::sample_argmax_wide<false>(values, allowed, rng);
#else
  return detail::sample_argmax_scan(values, allowed, rng);
#endif
}

[[gnu::always_inline]] inline ActionId GreedyPolicy::sample(StateId s,
                                                            std::span<const ActionId> allowed,
                                                            Rng& rng) const {
  return sample_argmax(q_->row(s), allowed, rng);
}

}  // namespace rmdp::learn
