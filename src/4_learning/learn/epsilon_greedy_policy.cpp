#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rmdp::learn {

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

}  // namespace rmdp::learn
