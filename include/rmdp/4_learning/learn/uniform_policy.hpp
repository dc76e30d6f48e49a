#pragma once

#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/4_learning/learn/policy.hpp"

namespace rmdp::learn {

/// pi_random of Section 4: uniform over the allowed actions A^s. Draws: one uniform_index.
class UniformPolicy {
 public:
  ActionId sample(StateId, std::span<const ActionId> allowed, Rng& rng) const {
    return allowed[uniform_index(rng, allowed.size())];
  }
  void distribution(StateId, std::span<const ActionId> allowed, std::span<double> out) const {
    for (std::size_t i = 0; i < allowed.size(); ++i)
      out[i] = 1.0 / static_cast<double>(allowed.size());
  }
};

static_assert(Policy<UniformPolicy>);

}  // namespace rmdp::learn
