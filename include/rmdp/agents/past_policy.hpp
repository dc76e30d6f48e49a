#pragma once
// A past abstract policy as the S2L-RL learner reads it (Algorithm 4's pi_past).

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "rmdp/abstraction/abstract_state.hpp"

namespace rmdp::agents {

/// A past abstract policy bound to the current task's abstraction (Algorithm 4's pi_past): for
/// every abstract state sigma of this task, the abstract actions that were greedy for sigma in the
/// source task (ties kept: one is drawn uniformly), or none when the source never met sigma — then
/// the learner falls back to a uniformly random allowed action (issue 5, section 2).
///
/// Plain flat data (CSR over sigma ids), so that the learner's inner loop is one lookup.
class PastPolicy {
 public:
  PastPolicy() = default;
  /// `greedy[sigma]` for every sigma of the task (empty = unknown to the source). Throws
  /// std::invalid_argument if an action id is not below num_abstract_actions.
  PastPolicy(std::string label, const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
             std::size_t num_abstract_actions);

  /// Where the policy came from (a file name, or a task), for statistics and messages.
  const std::string& label() const { return label_; }
  std::size_t num_abstract_states() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  bool knows(abstraction::AbstractStateId sigma) const { return offset_[sigma + 1] != offset_[sigma]; }
  std::span<const abstraction::AbstractActionId> greedy(abstraction::AbstractStateId sigma) const {
    return {greedy_.data() + offset_[sigma], offset_[sigma + 1] - offset_[sigma]};
  }
  /// How many sigma of the task the policy knows.
  std::size_t known_states() const;

 private:
  std::string label_;
  std::vector<std::size_t> offset_;
  std::vector<abstraction::AbstractActionId> greedy_;
};

}  // namespace rmdp::agents
