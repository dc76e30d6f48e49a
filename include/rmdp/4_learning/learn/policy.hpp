#pragma once

#include <concepts>
#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"

namespace rmdp::learn {

/// What a policy offers: a sample from pi(. | s) restricted to the allowed actions A^s, and the
/// whole distribution (aligned with `allowed`), which exact evaluation (Equation 1) needs.
///
/// Draw protocol, fixed so that runs are reproducible and re-implementable: policies draw from the
/// one Rng (mt19937_64) with rmdp::uniform_real / rmdp::uniform_index only.
template <class P>
concept Policy = requires(const P& policy, StateId s, std::span<const ActionId> allowed,
                          std::span<double> out, Rng& rng) {
  { policy.sample(s, allowed, rng) } -> std::same_as<ActionId>;
  { policy.distribution(s, allowed, out) } -> std::same_as<void>;
};

}  // namespace rmdp::learn
