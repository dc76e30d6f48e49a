#pragma once
// The one random generator of the toolkit and the draws made from it.
//
// Why not <random>'s distributions: the standard fixes the output of std::mt19937_64 but not that
// of uniform_int_distribution or uniform_real_distribution, so results would differ between
// standard libraries. The two draws below are fully specified, which makes every run
// bit-reproducible from its seed on any platform.

#include <cstddef>
#include <cstdint>
#include <random>

namespace rmdp {

/// The generator every learner, policy and environment of rmdp draws from: 64-bit Mersenne twister.
using Rng = std::mt19937_64;

/// Uniform double in [0, 1) from the top 53 bits of one draw.
inline double uniform_real(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

namespace detail {
__extension__ typedef unsigned __int128 uint128;  // GCC/Clang; __extension__ keeps -Wpedantic quiet
}  // namespace detail

/// Uniform integer in [0, n) for n >= 1, unbiased (Lemire's multiply-and-reject); usually one draw.
inline std::size_t uniform_index(Rng& rng, std::size_t n) {
  const std::uint64_t range = n;
  detail::uint128 m = static_cast<detail::uint128>(rng()) * range;
  auto low = static_cast<std::uint64_t>(m);
  if (low < range) {
    const std::uint64_t threshold = (0 - range) % range;
    while (low < threshold) {
      m = static_cast<detail::uint128>(rng()) * range;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::size_t>(m >> 64);
}

/// Seed of stream `stream` (a run, an environment) derived from a master seed with SplitMix64, so
/// that per-run generators are independent of how runs are scheduled on threads.
inline std::uint64_t derive_seed(std::uint64_t master, std::uint64_t stream) {
  std::uint64_t z = master + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace rmdp
