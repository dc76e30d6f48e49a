#pragma once
// Settings the agents' tests share.

#include <string>
#include <vector>

#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"

namespace rmdp::test {

/// Nothing abstracted: one sigma per state and one alpha per action.
inline abstraction::AbstractionSettings identity_settings() {
  abstraction::AbstractionSettings s;
  s.abstracted_types = std::vector<std::string>{};
  return s;
}

/// Exact traces (no cut-off), so that identities between learners hold to the last bit.
inline agents::S2lParameters exact_parameters() {
  agents::S2lParameters p;
  p.sarsa.trace_cutoff = 0.0;
  return p;
}

}  // namespace rmdp::test
