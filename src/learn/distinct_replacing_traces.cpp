#include "rmdp/learn/distinct_replacing_traces.hpp"

#include <stdexcept>
#include <string>

namespace rmdp::learn {

DistinctReplacingTraces::DistinctReplacingTraces(std::size_t num_entries, double decay, double cutoff)
    : decay_(decay), last_visit_(num_entries, 0), position_(num_entries, absent) {
  if (num_entries >= absent) throw std::invalid_argument("DistinctReplacingTraces: too many (state, action) pairs");
  if (!(decay >= 0.0 && decay <= 1.0))
    throw std::invalid_argument("DistinctReplacingTraces: decay gamma*lambda = " + std::to_string(decay) +
                                " is not in [0, 1]");
  if (!(cutoff >= 0.0 && cutoff < 1.0))
    throw std::invalid_argument("DistinctReplacingTraces: cut-off " + std::to_string(cutoff) + " is not in [0, 1)");
  powers_.push_back(1.0);
  if (cutoff == 0.0 || decay == 1.0) {
    window_ = unbounded;
  } else {
    // The ages k with decay^k >= cutoff, exactly as ReplacingTraces computes them.
    for (double next = decay; next >= cutoff; next *= decay) powers_.push_back(next);
    window_ = powers_.size();
  }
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
