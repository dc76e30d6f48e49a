#include "rmdp/4_learning/agents/policy_selector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::agents {
namespace {

std::string shown(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

PolicySelector::PolicySelector(std::size_t num_policies, double initial_temperature,
                               double temperature_step)
    : temperature_(initial_temperature),
      temperature_step_(temperature_step),
      sums_(num_policies, 0.0),
      counts_(num_policies, 0) {
  if (num_policies == 0) throw std::invalid_argument("PolicySelector: no policy to select from");
  // Both come from S2lParameters, a user's settings.
  if (!std::isfinite(initial_temperature))
    throw SettingsError("S2lParameters::initial_temperature",
                        "must be finite, got " + shown(initial_temperature));
  if (!std::isfinite(temperature_step))
    throw SettingsError("S2lParameters::temperature_step",
                        "must be finite, got " + shown(temperature_step));
}

double PolicySelector::value(std::size_t j) const {
  return counts_.at(j) == 0 ? 0.0 : sums_[j] / static_cast<double>(counts_[j]);
}

std::vector<double> PolicySelector::probabilities() const {
  std::vector<double> p(sums_.size());
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = temperature_ * value(j);
  const double top = *std::max_element(p.begin(), p.end());
  double total = 0.0;
  for (double& x : p) total += (x = std::exp(x - top));
  for (double& x : p) x /= total;
  return p;
}

std::size_t PolicySelector::select(Rng& rng) const {
  const double u = uniform_real(rng);
  if (sums_.size() == 1) return 0;
  const std::vector<double> p = probabilities();
  double cumulative = 0.0;
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    cumulative += p[j];
    if (u < cumulative) return j;
  }
  return p.size() - 1;
}

void PolicySelector::record(std::size_t j, double discounted_return) {
  sums_.at(j) += discounted_return;
  ++counts_[j];
  temperature_ += temperature_step_;
}

}  // namespace rmdp::agents
