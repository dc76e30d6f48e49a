#include "rmdp/learn/eligibility_traces.hpp"

#include <stdexcept>
#include <string>

namespace rmdp::learn {

ReplacingTraces::ReplacingTraces(std::size_t num_entries, double decay, double cutoff)
    : decay_(decay), cutoff_(cutoff), last_visit_(num_entries, never) {
  if (num_entries >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("ReplacingTraces: too many (state, action) pairs");
  if (!(decay >= 0.0 && decay <= 1.0))
    throw std::invalid_argument("ReplacingTraces: decay gamma*lambda = " + std::to_string(decay) + " is not in [0, 1]");
  if (!(cutoff >= 0.0 && cutoff < 1.0))
    throw std::invalid_argument("ReplacingTraces: cut-off " + std::to_string(cutoff) + " is not in [0, 1)");
  sink_ = static_cast<std::uint32_t>(num_entries);
  powers_.push_back(1.0);
  if (cutoff == 0.0 || decay == 1.0) {
    window_ = unbounded;
  } else {
    // Ages k with decay^k >= cutoff, the powers computed exactly as a full table would decay them.
    for (double next = decay; next >= cutoff; next *= decay) powers_.push_back(next);
    window_ = powers_.size();
  }
  buffer_.reserve(window_ == unbounded ? 1024 : 2 * window_);
}

void ReplacingTraces::clear() {
  episode_start_ = time_;
  buffer_start_ = time_;
  buffer_.clear();
}

void ReplacingTraces::visit(std::size_t entry) {
  const std::uint64_t now = time_;
  const std::uint64_t previous = last_visit_[entry];
  // The earlier visit of this pair, if still in the window, no longer carries a trace.
  if (previous != never && previous >= episode_start_ && (window_ == unbounded || now - previous < window_))
    buffer_[previous - buffer_start_] = sink_;
  if (window_ != unbounded && buffer_.size() >= 2 * window_) {
    // Keep only the last window_-1 slots; amortised O(1) per visit.
    const std::size_t drop = buffer_.size() - (window_ - 1);
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(drop));
    buffer_start_ += drop;
  }
  buffer_.push_back(static_cast<std::uint32_t>(entry));
  last_visit_[entry] = now;
  ++time_;
  if (window_ == unbounded && powers_.size() < buffer_.size()) powers_.push_back(powers_.back() * decay_);
}

double ReplacingTraces::trace(std::size_t entry) const {
  const std::uint64_t visited = last_visit_.at(entry);
  if (visited == never || visited < episode_start_) return 0.0;
  const std::uint64_t age = time_ - 1 - visited;
  if (window_ != unbounded && age >= window_) return 0.0;
  return powers_[static_cast<std::size_t>(age)];
}

}  // namespace rmdp::learn
