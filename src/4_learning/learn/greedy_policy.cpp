#include "rmdp/4_learning/learn/greedy_policy.hpp"

#include <algorithm>
#include <cstddef>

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

}  // namespace rmdp::learn
