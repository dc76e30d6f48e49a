#include "rmdp/4_learning/agents/s2l_rl.hpp"

#include <utility>

namespace rmdp::agents {

S2lRl::S2lRl(const abstraction::Abstraction& abstraction, const S2lParameters& parameters,
             std::vector<PastPolicy> past_policies)
    : abstraction_(&abstraction),
      concrete_(abstraction.num_states(), abstraction.num_actions(), parameters.sarsa),
      passive_(abstraction, parameters.sarsa),
      past_(std::move(past_policies)),
      selector_(2 + past_.size(), parameters.initial_temperature_for(past_.size()),
                parameters.temperature_step) {
  for (const PastPolicy& past : past_)
    if (past.num_states() != abstraction.num_abstract_states())
      throw std::invalid_argument("S2lRl: past policy " + past.label() + " is bound to " +
                                  std::to_string(past.num_states()) +
                                  " abstract states, the task has " +
                                  std::to_string(abstraction.num_abstract_states()));
}

}  // namespace rmdp::agents
