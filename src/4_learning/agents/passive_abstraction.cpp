#include "rmdp/4_learning/agents/passive_abstraction.hpp"

namespace rmdp::agents {

namespace {

const learn::SarsaLambdaParameters& validated(const learn::SarsaLambdaParameters& parameters) {
  learn::validate(parameters);
  return parameters;
}

}  // namespace

PassiveAbstraction::PassiveAbstraction(const abstraction::Abstraction& abstraction,
                                       const learn::SarsaLambdaParameters& parameters)
    : abstraction_(&abstraction),
      parameters_(validated(parameters)),
      q_(abstraction.num_abstract_states(), abstraction.num_abstract_actions(),
         parameters.initial_q),
      traces_(q_.num_entries(), parameters.discount * parameters.trace_decay,
              parameters.trace_cutoff) {}

}  // namespace rmdp::agents
