#pragma once

#include <cstddef>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/4_learning/learn/eligibility_traces.hpp"

namespace rmdp::learn {

/// The action-value function Q(s, a) of a tabular learner (Algorithm 1), owned by the learner and
/// read by policies through a const reference.
///
/// Stored flat, row-major, with ReplacingTraces::sink_slots extra "sink" cells after the last
/// entry: eligibility traces send the updates of superseded trace slots there, which keeps their
/// update loop free of branches. The sinks are never part of the table: q_matrix.hpp views the
/// |S| x |A| table as an Eigen matrix.
class QFunction {
 public:
  QFunction(std::size_t num_states, std::size_t num_actions, double initial_value = 0.0);

  std::size_t num_states() const { return num_states_; }
  std::size_t num_actions() const { return num_actions_; }
  std::size_t num_entries() const { return num_states_ * num_actions_; }
  std::size_t index(StateId s, ActionId a) const { return s * num_actions_ + a; }

  double operator()(StateId s, ActionId a) const { return values_[index(s, a)]; }
  double& operator()(StateId s, ActionId a) { return values_[index(s, a)]; }
  /// Q(s, ·) as a contiguous array of num_actions() values.
  const double* row(StateId s) const { return values_.data() + s * num_actions_; }

  /// Flat storage of num_entries() + ReplacingTraces::sink_slots doubles; the last ones are the
  /// sinks.
  double* data() { return values_.data(); }
  const double* data() const { return values_.data(); }

  void fill(double value);

 private:
  std::size_t num_states_;
  std::size_t num_actions_;
  std::vector<double> values_;
};

}  // namespace rmdp::learn
