#pragma once
// The hot paths of ReplacingTraces, inline because Sarsa(lambda) calls both on every step.
// eligibility_traces.hpp includes this after its class; include that header, not this one.

#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "rmdp/4_learning/learn/eligibility_traces.hpp"

namespace rmdp::learn {

inline void ReplacingTraces::visit(std::size_t entry) {
  // The earlier visit of this pair, if still active, no longer carries a trace: its slot is sent
  // to a sink chosen by the slot's time, so that a pair revisited step after step (an agent
  // pushing against a wall) does not chain every update through one memory cell. Times start at 1
  // and last_visit_ at 0, so one comparison with the oldest active time decides.
  // Whether there is one is no branch: a good part of the visits on a small model revisit a pair,
  // in no pattern a predictor learns. Without one, the spare slot 0 is written instead.
  const auto previous = static_cast<std::uint64_t>(last_visit_[entry]);
  const std::uint64_t superseded = 0 - static_cast<std::uint64_t>(previous >= active_from_);
  buffer_[(first_slot + previous - buffer_start_) & superseded] =
      static_cast<Slot>(sink_ + static_cast<std::uint32_t>(previous % sink_slots));
  if (buffer_.size() >= buffer_limit_) [[unlikely]]
    drop_expired();
  buffer_.push_back(static_cast<Slot>(entry));
  last_visit_[entry] = static_cast<Time>(time_++);
  if (active_ < window_) {
    ++active_;
    if (powers_.size() < active_) [[unlikely]]
      powers_.push_back(powers_.back() * decay_);  // exact mode: the table grows with the episode
  } else {
    ++active_from_;
  }
}

inline void ReplacingTraces::add_to(double* values, double scale) const {
  // The buffer holds the visits oldest first and powers_[k] is the trace of age k: walk back from
  // one past the newest visit. (Written out here rather than through a helper: with one, GCC
  // stops inlining add_to at Sarsa(lambda)'s terminal update.)
  const Slot* end = buffer_.data() + buffer_.size();
  const double* power = powers_.data();
  std::size_t k = 0;
#if defined(__SSE2__)
  // Two ages per iteration: one mulpd gives both increments (each lane rounds as mulsd would),
  // then two scalar additions in slot order, so every value is the same bit for bit as the scalar
  // loop's (a sink may appear in both slots only with sink_slots < 2).
  const __m128d scale2 = _mm_set1_pd(scale);
  for (; k + 2 <= active_; k += 2) {
    const __m128d increment = _mm_mul_pd(_mm_loadu_pd(power + k), scale2);
    const Slot* at = end - k;
    values[static_cast<std::uint32_t>(at[-1])] += _mm_cvtsd_f64(increment);
    values[static_cast<std::uint32_t>(at[-2])] +=
        _mm_cvtsd_f64(_mm_unpackhi_pd(increment, increment));
  }
#endif
  for (; k < active_; ++k)
    values[static_cast<std::uint32_t>(end[-1 - static_cast<std::ptrdiff_t>(k)])] +=
        scale * power[k];
}

}  // namespace rmdp::learn
