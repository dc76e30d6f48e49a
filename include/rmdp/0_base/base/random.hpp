#pragma once
// The one random generator of the toolkit and the draws made from it.
//
// Why not <random>'s distributions: the standard fixes the output of std::mt19937_64 but not that
// of uniform_int_distribution or uniform_real_distribution, so results would differ between
// standard libraries. The two draws below are fully specified, which makes every run
// bit-reproducible from its seed on any platform.

#include <cstddef>
#include <cstdint>

namespace rmdp {

/// The generator every learner, policy and environment of rmdp draws from: the 64-bit Mersenne
/// twister, MT19937-64, whose output the C++ standard fixes (std::mt19937_64: the same seed gives
/// the same numbers). Written out here so that rmdp's headers need not include <random>. A uniform
/// random bit generator: it can drive the standard's algorithms too (std::shuffle).
class Rng {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type default_seed = 5489u;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }

  Rng() : Rng(default_seed) {}
  explicit Rng(result_type seed) { this->seed(seed); }

  void seed(result_type value) {
    state_[0] = value;
    for (std::size_t i = 1; i < n; ++i)
      state_[i] = 6364136223846793005ULL * (state_[i - 1] ^ (state_[i - 1] >> 62)) + i;
    next_ = n;
  }

  result_type operator()() {
    if (next_ >= n) twist();
    return temper(state_[next_++]);
  }

  /// The draw operator() would return next, without taking it. With take_if, a computation that
  /// needs the draw only in some cases (an exploration step, say) can compute with it before it
  /// knows whether it takes it, and without a branch on which case it is in.
  result_type peek() {
    if (next_ >= n) twist();
    return temper(state_[next_]);
  }
  /// Right after peek(): takes the peeked draw when `take` (the generator is then where
  /// operator() would have left it), else leaves it to be drawn next.
  void take_if(bool take) { next_ += static_cast<std::size_t>(take); }

  void discard(unsigned long long draws) {
    for (; draws != 0; --draws) (*this)();
  }

  /// Whether both will draw the same numbers. (A generator whose words are used up equals the one
  /// that has already twisted them, as peek() does.)
  friend bool operator==(const Rng& a, const Rng& b) {
    Rng x = a, y = b;
    if (x.next_ >= n) x.twist();
    if (y.next_ >= n) y.twist();
    if (x.next_ != y.next_) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (x.state_[i] != y.state_[i]) return false;
    return true;
  }

 private:
  static constexpr std::size_t n = 312, m = 156;
  static constexpr result_type upper = ~result_type{0} << 31, lower = ~upper;
  static constexpr result_type matrix = 0xb5026f5aa96619e9ULL;

  static result_type temper(result_type z) {
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }

  // All n words at once, as the standard's definition in its usual form (libstdc++'s too).
  void twist() {
    const auto mix = [](result_type high, result_type low, result_type far) {
      const result_type y = (high & upper) | (low & lower);
      // The matrix term by a mask, not a branch: y's low bit is random, so a branch on it
      // mispredicted on every other word of the twist.
      return far ^ (y >> 1) ^ (matrix & (0 - (y & 1)));
    };
    std::size_t k = 0;
    for (; k < n - m; ++k) state_[k] = mix(state_[k], state_[k + 1], state_[k + m]);
    for (; k < n - 1; ++k) state_[k] = mix(state_[k], state_[k + 1], state_[k + m - n]);
    state_[n - 1] = mix(state_[n - 1], state_[0], state_[m - 1]);
    next_ = 0;
  }

  result_type state_[n];
  std::size_t next_ = n;
};

/// Uniform double in [0, 1) from the top 53 bits of one draw.
inline double uniform_real(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

namespace detail {
__extension__ typedef unsigned __int128 uint128;  // GCC/Clang; __extension__ keeps -Wpedantic quiet

/// The rejection step of Lemire's multiply-and-reject, for a first product m = draw * range whose
/// low half is below range: draws again while the low half is below (2^64 - range) mod range.
inline uint128 redraw_if_biased(Rng& rng, uint128 m, std::uint64_t range) {
  const std::uint64_t threshold = (0 - range) % range;
  while (static_cast<std::uint64_t>(m) < threshold) m = static_cast<uint128>(rng()) * range;
  return m;
}
}  // namespace detail

/// Uniform integer in [0, n) for n >= 1, unbiased (Lemire's multiply-and-reject); usually one draw.
inline std::size_t uniform_index(Rng& rng, std::size_t n) {
  const std::uint64_t range = n;
  detail::uint128 m = static_cast<detail::uint128>(rng()) * range;
  if (static_cast<std::uint64_t>(m) < range) m = detail::redraw_if_biased(rng, m, range);
  return static_cast<std::size_t>(m >> 64);
}

/// uniform_index(rng, n) when `take`, with the same draws; when not, no draw and an unspecified
/// index in [0, n). No branch on `take` (Rng::peek, Rng::take_if), only on the rare rejection.
inline std::size_t uniform_index_if(Rng& rng, std::size_t n, bool take) {
  const std::uint64_t range = n;
  detail::uint128 m = static_cast<detail::uint128>(rng.peek()) * range;
  rng.take_if(take);
  if (static_cast<std::uint64_t>(m) < range && take) [[unlikely]]
    m = detail::redraw_if_biased(rng, m, range);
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
