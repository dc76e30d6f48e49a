#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

#include <stdexcept>
#include <string>

namespace rmdp::learn {
namespace {

void require_unit(const char* name, double value, bool open_top = false) {
  if (!(value >= 0.0 && (open_top ? value < 1.0 : value <= 1.0)))
    throw std::invalid_argument(std::string("Sarsa(lambda): ") + name + " must be in [0, 1" +
                                (open_top ? ")" : "]") + ", got " + std::to_string(value));
}

}  // namespace

void validate(const SarsaLambdaParameters& p) {
  require_unit("mu", p.learning_rate);
  require_unit("epsilon", p.epsilon);
  require_unit("gamma", p.discount, true);
  require_unit("lambda", p.trace_decay);
  if (!(p.trace_cutoff >= 0.0 && p.trace_cutoff <= SarsaLambda::max_trace_cutoff))
    throw std::invalid_argument("Sarsa(lambda): the trace cut-off must be in [0, 1e-4], got " +
                                std::to_string(p.trace_cutoff));
}

SarsaLambda::SarsaLambda(std::size_t num_states, std::size_t num_actions,
                         const SarsaLambdaParameters& parameters)
    : parameters_(parameters),
      q_(num_states, num_actions, parameters.initial_q),
      traces_(num_states * num_actions, 0.0, 0.0) {
  set_learning_rate(parameters.learning_rate);
  set_epsilon(parameters.epsilon);
  require_unit("gamma", parameters.discount, true);
  require_unit("lambda", parameters.trace_decay);
  set_trace_cutoff(parameters.trace_cutoff);
}

void SarsaLambda::set_learning_rate(double mu) {
  require_unit("mu", mu);
  parameters_.learning_rate = mu;
}

void SarsaLambda::set_discount(double gamma) {
  require_unit("gamma", gamma, true);
  parameters_.discount = gamma;
  rebuild_traces();
}

void SarsaLambda::set_trace_decay(double lambda) {
  require_unit("lambda", lambda);
  parameters_.trace_decay = lambda;
  rebuild_traces();
}

void SarsaLambda::set_epsilon(double epsilon) {
  require_unit("epsilon", epsilon);
  parameters_.epsilon = epsilon;
}

void SarsaLambda::set_trace_cutoff(double cutoff) {
  if (!(cutoff >= 0.0 && cutoff <= max_trace_cutoff))
    throw std::invalid_argument("Sarsa(lambda): the trace cut-off must be in [0, 1e-4], got " +
                                std::to_string(cutoff));
  parameters_.trace_cutoff = cutoff;
  rebuild_traces();
}

void SarsaLambda::rebuild_traces() {
  traces_ = ReplacingTraces(q_.num_entries(), parameters_.discount * parameters_.trace_decay,
                            parameters_.trace_cutoff);
}

}  // namespace rmdp::learn
