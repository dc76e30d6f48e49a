#pragma once

#include <span>

#include "rmdp/core/ids.hpp"
#include "rmdp/core/random.hpp"
#include "rmdp/learn/policy.hpp"

namespace rmdp::learn {

/// pi_random of Section 4: uniform over the allowed actions A^s. Draws: one uniform_index.
class UniformPolicy {
 public:
  core::ActionId sample(core::StateId, std::span<const core::ActionId> allowed, Rng& rng) const {
    return allowed[uniform_index(rng, allowed.size())];
  }
  void distribution(core::StateId, std::span<const core::ActionId> allowed,
                    std::span<double> out) const {
    for (std::size_t i = 0; i < allowed.size(); ++i)
      out[i] = 1.0 / static_cast<double>(allowed.size());
  }
};

static_assert(Policy<UniformPolicy>);

}  // namespace rmdp::learn
