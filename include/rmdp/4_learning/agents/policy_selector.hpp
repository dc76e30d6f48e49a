#pragma once
// The policy choice of S2L-RL (Algorithm 4): softmax over tau * W_j, W_j the average discounted
// return of the episodes that followed policy j, tau raised by delta_tau after every episode.

#include <cstddef>
#include <vector>

#include "rmdp/0_base/base/random.hpp"

namespace rmdp::agents {

/// Boltzmann selection among np + 2 policies (Algorithm 4): P(j) = e^{tau W_j} / sum_p e^{tau W_p},
/// W_j the mean of the discounted returns recorded for j (0 while j was never followed, as the
/// algorithm initialises W_i with 0), tau <- tau + delta_tau per episode.
///
/// Draws: exactly one uniform_real per select(), compared with the cumulative probabilities in
/// policy order (the last policy takes what rounding leaves).
class PolicySelector {
 public:
  /// The temperatures are S2lParameters::initial_temperature and ::temperature_step: throws
  /// rmdp::SettingsError naming the first that is not finite; std::invalid_argument when
  /// num_policies is 0.
  PolicySelector(std::size_t num_policies, double initial_temperature, double temperature_step);

  std::size_t num_policies() const { return sums_.size(); }
  double temperature() const { return temperature_; }
  /// W_j.
  double value(std::size_t j) const;
  /// How many episodes followed j.
  std::size_t count(std::size_t j) const { return counts_.at(j); }
  /// The current selection probabilities (computed stably: exponents shifted by their maximum).
  std::vector<double> probabilities() const;
  std::size_t select(Rng& rng) const;
  /// Records that an episode followed j with this discounted return (updates W_j), then raises tau.
  void record(std::size_t j, double discounted_return);

 private:
  double temperature_;
  double temperature_step_;
  std::vector<double> sums_;
  std::vector<std::size_t> counts_;
};

}  // namespace rmdp::agents
