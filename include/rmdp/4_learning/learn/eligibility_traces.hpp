#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "rmdp/0_base/base/prefetch.hpp"
#include "rmdp/4_learning/learn/detail/table_allocator.hpp"

namespace rmdp::learn {

/// Replacing eligibility traces of Algorithm 1 (and of Algorithms 2-3 over (sigma, alpha)):
/// eta_{t+1}(x) = 1 for the pair visited at t, gamma*lambda*eta_t(x) for every other pair,
/// reset to 0 at the start of each episode.
///
/// Sparse by construction: the trace of a pair visited k steps ago is (gamma*lambda)^k, so the
/// active pairs are exactly the visits of the last W steps, kept in visit order in a sliding
/// buffer. Nothing is decayed in place; an update walks the window once and multiplies by a
/// precomputed power table (built by repeated multiplication, so values equal a full-table
/// implementation bit for bit). A revisited pair's older slot is redirected to one of
/// `sink_slots` scratch entries after the table, so that an update needs no branch.
///
/// Cut-off c > 0: W is the number of ages k with (gamma*lambda)^k >= c, i.e. every trace below c is
/// treated as 0 (so each update differs from the exact one by less than |scale| * c per dropped
/// pair). c = 0 (or gamma*lambda = 1) keeps the whole episode: exact Algorithm 1.
class ReplacingTraces {
 public:
  static constexpr std::size_t unbounded = std::numeric_limits<std::size_t>::max();

  /// Scratch entries add_to writes after the table: `values` needs num_entries + sink_slots slots.
  static constexpr std::size_t sink_slots = 8;

  /// `num_entries` pairs (indices 0..num_entries-1; num_entries.. are the sinks).
  ReplacingTraces(std::size_t num_entries, double decay, double cutoff);

  /// eta <- 0 (new episode). O(1).
  void clear();
  /// Advances one step: eta(entry) <- 1, every other trace multiplied by the decay. Amortised O(1).
  void visit(std::size_t entry);
  /// values[x] += scale * eta(x) for every active pair x, in O(active_slots()); `values` has
  /// num_entries + sink_slots slots (the sinks receive garbage). Each addition rounds as the
  /// scalar values[x] += scale * eta(x) does, with or without vector instructions.
  void add_to(double* values, double scale) const;
  /// A hint (no effect on any value): entries first..first+count-1 will be visited soon.
  void prefetch(std::size_t first, std::size_t count) const {
    prefetch_line(last_visit_.data() + first);
    prefetch_line(last_visit_.data() + first + count - 1);
  }
  /// eta(entry) now (for tests and inspection).
  double trace(std::size_t entry) const;

  /// Number of steps whose visits are still active (window length, including superseded slots).
  std::size_t active_slots() const { return active_; }
  std::size_t window() const { return window_; }
  double decay() const { return decay_; }
  double cutoff() const { return cutoff_; }
  std::size_t num_entries() const { return last_visit_.size(); }

 private:
  /// Keeps only the last window_-1 slots of the buffer; amortised O(1) per visit.
  void drop_expired();

  // The elements of the two arrays a visit writes have types of their own, so that the compiler
  // knows those writes leave the counters below as they are (it would reload them after each).
  enum class Time : std::uint64_t {};
  enum class Slot : std::uint32_t {};

  double decay_;
  double cutoff_;
  std::size_t window_;
  std::size_t buffer_limit_;        // compact the buffer when it reaches this size
  std::uint32_t sink_;              // the first sink entry
  std::uint64_t time_ = 1;          // time of the next visit; times count visits over all episodes
  std::uint64_t active_from_ = 1;   // time of the oldest visit that still carries a trace
  std::size_t active_ = 0;          // time_ - active_from_ (superseded slots included)
  std::uint64_t buffer_start_ = 1;  // time of buffer_[first_slot]
  // Per pair, time of its last visit (0 = never); huge pages on a large table, since a step reads
  // it at a new state's row.
  std::vector<Time, detail::TableAllocator<Time>> last_visit_;
  // buffer_[first_slot + i]: the entry visited at time buffer_start_ + i (or a sink); buffer_[0]
  // a spare slot that visit() writes when there is no active earlier visit to redirect.
  static constexpr std::size_t first_slot = 1;
  std::vector<Slot> buffer_;
  std::vector<double> powers_;  // powers_[k] = decay^k by repeated multiplication
};

}  // namespace rmdp::learn

#include "rmdp/4_learning/learn/detail/eligibility_traces.hpp"  // IWYU pragma: export
