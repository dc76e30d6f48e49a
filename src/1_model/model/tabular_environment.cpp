#include "rmdp/1_model/model/tabular_environment.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rmdp::model {

TabularEnvironment::TabularEnvironment(const TabularRmdp& model, std::uint64_t seed)
    : model_(&model), rng_(seed), horizon_(model.horizon()) {
  const auto b0 = model.initial_distribution();
  initial_cdf_.resize(b0.size());
  double sum = 0.0;
  for (std::size_t s = 0; s < b0.size(); ++s) initial_cdf_[s] = (sum += b0[s]);
}

void TabularEnvironment::set_horizon(std::size_t horizon) {
  if (horizon == 0)
    throw std::invalid_argument("the horizon (maximum steps per episode) must be at least 1");
  horizon_ = horizon;
}

std::size_t TabularEnvironment::first_above(double u) const {
  // std::upper_bound's answer by a search whose steps depend on the size alone, each halving the
  // range with a select rather than a branch: the start state is random, so a branching search
  // mispredicts about every other step, once per episode.
  const double* cdf = initial_cdf_.data();
  std::size_t base = 0, n = initial_cdf_.size();
  while (n > 1) {
    const std::size_t half = n / 2;
    base += half & (0 - static_cast<std::size_t>(cdf[base + half - 1] <= u));
    n -= half;
  }
  return base + static_cast<std::size_t>(cdf[base] <= u);
}

StateId TabularEnvironment::reset(std::uint64_t seed) {
  rng_.seed(seed);
  return reset();
}

StateId TabularEnvironment::reset() {
  // Scale the draw by the CDF's total so that rounding in b0 can never select past the last state.
  const double u = uniform_real(rng_) * initial_cdf_.back();
  // The first state whose CDF exceeds u has b0 > 0. Should rounding put u at the total, take the
  // last state of positive probability instead.
  std::size_t first = first_above(u);
  if (first == initial_cdf_.size())
    first = static_cast<std::size_t>(
        std::lower_bound(initial_cdf_.begin(), initial_cdf_.end(), initial_cdf_.back()) -
        initial_cdf_.begin());
  state_ = static_cast<StateId>(first);
  steps_ = 0;
  return state_;
}

const Outcome& TabularEnvironment::draw_outcome_walk(StateId s, ActionId a,
                                                     std::span<const Outcome> outcomes) {
  if (outcomes.empty())
    throw std::invalid_argument("action " + std::to_string(a) + " is not allowed in state " +
                                std::to_string(s));
  double u = uniform_real(rng_);
  for (const Outcome& o : outcomes) {
    if (u < o.probability) return o;
    u -= o.probability;
  }
  return outcomes.back();
}

StepResult TabularEnvironment::sample_step(ActionId a, std::span<const Outcome> outcomes) {
  if (outcomes.empty())
    throw std::invalid_argument("action " + std::to_string(a) + " is not allowed in state " +
                                std::to_string(state_));
  const Outcome* chosen = &outcomes.back();
  double u = uniform_real(rng_);
  for (const Outcome& o : outcomes) {
    if (u < o.probability) {
      chosen = &o;
      break;
    }
    u -= o.probability;
  }
  return enter(*chosen);
}

}  // namespace rmdp::model
