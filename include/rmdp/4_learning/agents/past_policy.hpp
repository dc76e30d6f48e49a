#pragma once
// A past abstract policy pi_past of Algorithm 4 as the learner reads it: for each sigma of the
// task being learned, the set of tied greedy alphas (CSR arrays), or nothing.

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

namespace rmdp::agents {

/// pi_past of Algorithm 4 over one task's abstraction. The learner draws pi_past(sigma) uniformly
/// from greedy(sigma) and grounds it with Abstraction::grounding (which falls back to A^s when the
/// alpha is not instantiable in s); for a sigma the policy does not know it acts uniformly at
/// random. Where the greedy sets come from (a policy file bound by name, a policy learned in the
/// same process) is the caller's business: see transfer::bind_past_policy.
class PastPolicy {
 public:
  /// The policy given by its greedy sets: `greedy[sigma]` for every sigma of the task (empty =
  /// unknown); each set is kept in increasing id order. `source_task` is the parameters of the task
  /// the policy was learned on, for reports. Throws std::invalid_argument when an id is not below
  /// num_abstract_actions.
  PastPolicy(std::string label,
             const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
             std::size_t num_abstract_actions,
             std::vector<std::pair<std::string, std::string>> source_task = {});

  /// Number of sigmas of the task (the size of the CSR index).
  std::size_t num_states() const { return offset_.size() - 1; }
  /// True when the policy names at least one alpha for sigma (sigma < num_states()).
  bool knows(abstraction::AbstractStateId sigma) const {
    return offset_[sigma + 1] != offset_[sigma];
  }
  /// pi_past(sigma) as the set of tied greedy alphas, increasing; empty when !knows(sigma).
  /// sigma < num_states(), unchecked: this is the learner's inner loop.
  std::span<const abstraction::AbstractActionId> greedy(abstraction::AbstractStateId sigma) const {
    return {action_.data() + offset_[sigma], offset_[sigma + 1] - offset_[sigma]};
  }
  /// The number of sigmas the policy knows.
  std::size_t known_states() const { return known_states_; }

  /// The policy's name for reports, e.g. `goalA.policy.json (goal=c14)`.
  const std::string& label() const { return label_; }
  const std::vector<std::pair<std::string, std::string>>& source_task() const {
    return source_task_;
  }

 private:
  std::vector<std::size_t> offset_{0};
  std::vector<abstraction::AbstractActionId> action_;
  std::size_t known_states_ = 0;
  std::string label_;
  std::vector<std::pair<std::string, std::string>> source_task_;
};

}  // namespace rmdp::agents
