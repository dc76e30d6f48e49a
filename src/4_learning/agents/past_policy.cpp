#include "rmdp/4_learning/agents/past_policy.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace rmdp::agents {

PastPolicy::PastPolicy(std::string label,
                       const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
                       std::size_t num_abstract_actions,
                       std::vector<std::pair<std::string, std::string>> source_task)
    : label_(std::move(label)), source_task_(std::move(source_task)) {
  offset_.reserve(greedy.size() + 1);
  for (const auto& actions : greedy) {
    const std::size_t begin = action_.size();
    for (const abstraction::AbstractActionId alpha : actions) {
      if (alpha >= num_abstract_actions)
        throw std::invalid_argument("PastPolicy " + label_ + ": abstract action id " +
                                    std::to_string(alpha) + " out of range (the task has " +
                                    std::to_string(num_abstract_actions) + ")");
      action_.push_back(alpha);
    }
    std::sort(action_.begin() + static_cast<std::ptrdiff_t>(begin), action_.end());
    offset_.push_back(action_.size());
    if (action_.size() > begin) ++known_states_;
  }
}

}  // namespace rmdp::agents
