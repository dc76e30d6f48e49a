#include "rmdp/4_learning/learn/softmax_policy.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace rmdp::learn {

SoftmaxPolicy::SoftmaxPolicy(const QFunction& q, double temperature) : q_(&q), temperature_(1.0) {
  set_temperature(temperature);
}

void SoftmaxPolicy::set_temperature(double temperature) {
  if (!(temperature > 0.0) || !std::isfinite(temperature))
    throw std::invalid_argument("SoftmaxPolicy: temperature must be positive and finite, got " +
                                std::to_string(temperature));
  temperature_ = temperature;
}

void SoftmaxPolicy::distribution(StateId s, std::span<const ActionId> allowed,
                                 std::span<double> out) const {
  const double* values = q_->row(s);
  double best = values[allowed[0]];
  for (ActionId a : allowed) best = std::max(best, values[a]);
  double total = 0.0;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    total += out[i] = std::exp((values[allowed[i]] - best) / temperature_);
  for (std::size_t i = 0; i < allowed.size(); ++i) out[i] /= total;
}

ActionId SoftmaxPolicy::sample(StateId s, std::span<const ActionId> allowed, Rng& rng) const {
  thread_local std::vector<double> p;
  p.resize(allowed.size());
  distribution(s, allowed, p);
  double u = uniform_real(rng);
  for (std::size_t i = 0; i + 1 < allowed.size(); ++i) {
    if (u < p[i]) return allowed[i];
    u -= p[i];
  }
  return allowed.back();
}

}  // namespace rmdp::learn
