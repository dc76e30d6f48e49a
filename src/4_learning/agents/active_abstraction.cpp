#include "rmdp/4_learning/agents/active_abstraction.hpp"

namespace rmdp::agents {

ActiveAbstraction::ActiveAbstraction(const abstraction::Abstraction& abstraction,
                                     const learn::SarsaLambdaParameters& parameters)
    : abstraction_(&abstraction),
      learner_(abstraction.num_abstract_states(), abstraction.num_abstract_actions(), parameters) {}

}  // namespace rmdp::agents
