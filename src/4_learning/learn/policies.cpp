#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/softmax_policy.hpp"

namespace rmdp::learn {

void GreedyPolicy::distribution(StateId s, std::span<const ActionId> allowed,
                                std::span<double> out) const {
  const double* values = q_->row(s);
  double best = values[allowed[0]];
  for (ActionId a : allowed) best = std::max(best, values[a]);
  std::size_t ties = 0;
  for (std::size_t i = 0; i < allowed.size(); ++i) ties += values[allowed[i]] == best;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    out[i] = values[allowed[i]] == best ? 1.0 / static_cast<double>(ties) : 0.0;
}

EpsilonGreedyPolicy::EpsilonGreedyPolicy(const QFunction& q, double epsilon)
    : greedy_(q), epsilon_(0.0), explore_below_(0) {
  set_epsilon(epsilon);
}

void EpsilonGreedyPolicy::set_epsilon(double epsilon) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0))
    throw std::invalid_argument("EpsilonGreedyPolicy: epsilon must be in [0, 1], got " +
                                std::to_string(epsilon));
  epsilon_ = epsilon;
  explore_below_ = static_cast<std::uint64_t>(std::ceil(epsilon * 0x1.0p53));
}

void EpsilonGreedyPolicy::distribution(StateId s, std::span<const ActionId> allowed,
                                       std::span<double> out) const {
  greedy_.distribution(s, allowed, out);
  const double uniform = epsilon_ / static_cast<double>(allowed.size());
  for (std::size_t i = 0; i < allowed.size(); ++i) out[i] = (1.0 - epsilon_) * out[i] + uniform;
}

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
