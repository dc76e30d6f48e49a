#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rmdp::learn {

/// Replacing eligibility traces of Algorithm 1 (and of Algorithms 2-3 over (sigma, alpha)):
/// eta_{t+1}(x) = 1 for the pair visited at t, gamma*lambda*eta_t(x) for every other pair,
/// reset to 0 at the start of each episode.
///
/// Sparse by construction: the trace of a pair visited k steps ago is (gamma*lambda)^k, so the
/// active pairs are exactly the visits of the last W steps, kept in visit order in a sliding
/// buffer. Nothing is decayed in place; an update walks the window once and multiplies by a
/// precomputed power table (built by repeated multiplication, so values equal a full-table
/// implementation bit for bit). A revisited pair's older slot is redirected to a sink entry.
///
/// Cut-off c > 0: W is the number of ages k with (gamma*lambda)^k >= c, i.e. every trace below c is
/// treated as 0 (so each update differs from the exact one by less than |scale| * c per dropped
/// pair). c = 0 (or gamma*lambda = 1) keeps the whole episode: exact Algorithm 1.
class ReplacingTraces {
 public:
  static constexpr std::size_t unbounded = std::numeric_limits<std::size_t>::max();

  /// `num_entries` pairs (indices 0..num_entries-1; index num_entries is the sink).
  ReplacingTraces(std::size_t num_entries, double decay, double cutoff);

  /// eta <- 0 (new episode). O(1).
  void clear();
  /// Advances one step: eta(entry) <- 1, every other trace multiplied by the decay.
  void visit(std::size_t entry);
  /// values[x] += scale * eta(x) for every active pair x; `values` has num_entries + 1 slots.
  void add_to(double* values, double scale) const {
    const std::uint32_t* slot = buffer_.data() + buffer_.size();
    const double* power = powers_.data();
    for (std::size_t k = 0, n = active_slots(); k < n; ++k) values[*--slot] += scale * power[k];
  }
  /// eta(entry) now (for tests and inspection).
  double trace(std::size_t entry) const;

  /// Number of steps whose visits are still active (window length, including superseded slots).
  std::size_t active_slots() const {
    const std::uint64_t age = time_ - episode_start_;
    return window_ == unbounded || age < window_ ? static_cast<std::size_t>(age) : window_;
  }
  std::size_t window() const { return window_; }
  double decay() const { return decay_; }
  double cutoff() const { return cutoff_; }
  std::size_t num_entries() const { return last_visit_.size(); }

 private:
  static constexpr std::uint64_t never = std::numeric_limits<std::uint64_t>::max();

  double decay_;
  double cutoff_;
  std::size_t window_;
  std::uint32_t sink_;
  std::uint64_t time_ = 0;           // number of visits so far, over all episodes
  std::uint64_t episode_start_ = 0;  // time_ at the last clear()
  std::uint64_t buffer_start_ = 0;   // time of buffer_[0]
  std::vector<std::uint64_t> last_visit_;
  std::vector<std::uint32_t> buffer_;  // entry visited at time buffer_start_ + i (or the sink)
  std::vector<double> powers_;        // powers_[k] = decay^k by repeated multiplication
};

}  // namespace rmdp::learn
