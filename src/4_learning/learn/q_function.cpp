#include "rmdp/4_learning/learn/q_function.hpp"

#include <algorithm>

namespace rmdp::learn {

QFunction::QFunction(std::size_t num_states, std::size_t num_actions, double initial_value)
    : num_states_(num_states),
      num_actions_(num_actions),
      values_(num_states * num_actions + ReplacingTraces::sink_slots, initial_value) {}

void QFunction::fill(double value) {
  std::fill(values_.begin(), values_.end(), value);
}

}  // namespace rmdp::learn
