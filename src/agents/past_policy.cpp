#include "rmdp/agents/past_policy.hpp"

#include <stdexcept>
#include <utility>

namespace rmdp::agents {

PastPolicy::PastPolicy(std::string label, const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
                       std::size_t num_abstract_actions)
    : label_(std::move(label)) {
  offset_.reserve(greedy.size() + 1);
  offset_.push_back(0);
  for (const auto& actions : greedy) {
    for (const abstraction::AbstractActionId alpha : actions) {
      if (alpha >= num_abstract_actions)
        throw std::invalid_argument("PastPolicy " + label_ + ": abstract action id " + std::to_string(alpha) +
                                    " out of range (the task has " + std::to_string(num_abstract_actions) + ")");
      greedy_.push_back(alpha);
    }
    offset_.push_back(greedy_.size());
  }
}

std::size_t PastPolicy::known_states() const {
  std::size_t known = 0;
  for (std::size_t sigma = 0; sigma + 1 < offset_.size(); ++sigma) known += knows(static_cast<abstraction::AbstractStateId>(sigma));
  return known;
}

}  // namespace rmdp::agents
