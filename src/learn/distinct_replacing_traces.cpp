#include "rmdp/learn/distinct_replacing_traces.hpp"

#include "rmdp/learn/eligibility_traces.hpp"

#include <stdexcept>
#include <string>

namespace rmdp::learn {

DistinctReplacingTraces::DistinctReplacingTraces(std::size_t num_entries, double decay, double cutoff)
    : decay_(decay), last_visit_(num_entries, 0), position_(num_entries, absent) {
  if (num_entries >= absent) throw std::invalid_argument("DistinctReplacingTraces: too many (state, action) pairs");
  window_ = detail::trace_window("DistinctReplacingTraces", decay, cutoff, powers_, unbounded);
}

void DistinctReplacingTraces::clear() {
  for (const std::uint32_t entry : live_) position_[entry] = absent;
  live_.clear();
  episode_steps_ = 0;
}

double DistinctReplacingTraces::trace(std::size_t entry) const {
  if (position_.at(entry) == absent) return 0.0;
  const std::uint64_t age = time_ - last_visit_[entry];
  return age < window_ ? powers_[static_cast<std::size_t>(age)] : 0.0;
}

}  // namespace rmdp::learn
