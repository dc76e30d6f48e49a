#pragma once
// Replacing eligibility traces kept as a list of distinct pairs: for small tables (the abstract
// level of Algorithms 3 and 4) where few pairs recur and a visit-ordered window would mostly hold
// superseded slots.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rmdp::learn {

/// The replacing traces of Algorithm 1 (eta = 1 for the pair just visited, gamma*lambda*eta for
/// the others, 0 at the start of an episode) with the values of ReplacingTraces bit for bit (the
/// same cut-off window and the same power table), stored as the list of distinct pairs with a
/// live trace and the time of their last visit. An update costs O(distinct live pairs) instead of
/// O(window): the better choice when the table is small, as Q_ab over (sigma, alpha) is.
class DistinctReplacingTraces {
 public:
  static constexpr std::size_t unbounded = std::numeric_limits<std::size_t>::max();
  /// Same arguments and checks as ReplacingTraces (std::invalid_argument on a bad decay or cut-off).
  DistinctReplacingTraces(std::size_t num_entries, double decay, double cutoff);

  /// eta <- 0 (new episode). O(live pairs).
  void clear();
  /// Advances one step: eta(entry) <- 1, every other trace multiplied by the decay.
  void visit(std::size_t entry) {
    ++time_;
    last_visit_[entry] = time_;
    if (position_[entry] == absent) {
      position_[entry] = static_cast<std::uint32_t>(live_.size());
      live_.push_back(static_cast<std::uint32_t>(entry));
    }
    if (window_ == unbounded && powers_.size() < ++episode_steps_) powers_.push_back(powers_.back() * decay_);
  }
  /// values[x] += scale * eta(x) for every live pair x, dropping the pairs whose trace fell below
  /// the cut-off (swap-and-pop, so the order of the list changes but not the sums).
  void add_to(double* values, double scale) {
    for (std::size_t i = 0; i < live_.size();) {
      const std::uint32_t entry = live_[i];
      const std::uint64_t age = time_ - last_visit_[entry];
      if (age >= window_) {
        position_[entry] = absent;
        live_[i] = live_.back();
        live_.pop_back();
        if (i < live_.size()) position_[live_[i]] = static_cast<std::uint32_t>(i);
        continue;
      }
      values[entry] += scale * powers_[static_cast<std::size_t>(age)];
      ++i;
    }
  }
  /// eta(entry) now.
  double trace(std::size_t entry) const;
  std::size_t live_pairs() const { return live_.size(); }
  std::size_t window() const { return window_; }
  std::size_t num_entries() const { return last_visit_.size(); }

 private:
  static constexpr std::uint32_t absent = std::numeric_limits<std::uint32_t>::max();
  double decay_;
  std::size_t window_;
  std::uint64_t time_ = 0;
  std::size_t episode_steps_ = 0;          // exact mode: how far the power table must reach
  std::vector<std::uint64_t> last_visit_;  // per pair
  std::vector<std::uint32_t> position_;    // per pair, its index in live_, or absent
  std::vector<std::uint32_t> live_;
  std::vector<double> powers_;  // powers_[k] = decay^k by repeated multiplication, as ReplacingTraces
};

}  // namespace rmdp::learn
