#pragma once
// Prefetch hints for the next environment step of a learner (no effect on any value or draw).
// sarsa_lambda.hpp includes this; include that header, not this one.

#include <cstddef>
#include <span>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::learn::detail {

/// Any environment: no hint.
template <class Env>
inline void prefetch_step(const Env&, StateId, std::span<const ActionId>) {}

/// A compiled model: the step from s will read the outcome range of one (s, a) pair and then its
/// outcomes. Both addresses are known as soon as A^s is (the pairs of s are consecutive), long
/// before the action is chosen: asking for them now lets those loads overlap the action choice
/// instead of following it. On a table larger than the cache each is a miss (a pointer chase of
/// three or four misses per step otherwise). At most 8 lines of outcomes are asked for.
inline void prefetch_step(const model::TabularEnvironment& env, StateId s,
                          std::span<const ActionId> allowed) {
  if (allowed.empty()) return;
  const model::TabularRmdp& m = env.model();
  const std::size_t first = m.pair_begin(s), last = first + allowed.size() - 1;
  const std::size_t* offsets = m.data().outcome_offset.data();
  __builtin_prefetch(offsets + first);
  __builtin_prefetch(offsets + last + 1);
  const auto* from = reinterpret_cast<const char*>(m.outcomes(first).data());
  const std::span<const model::Outcome> tail = m.outcomes(last);
  const auto* to = reinterpret_cast<const char*>(tail.data() + tail.size());
  if (to - from > 8 * 64) return;
  for (const char* line = from; line < to; line += 64) __builtin_prefetch(line);
  __builtin_prefetch(to - 1);
}

}  // namespace rmdp::learn::detail
