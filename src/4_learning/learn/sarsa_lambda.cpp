#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::learn {
namespace {

std::string shown(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// What is wrong with a value that must lie in [0, 1] (or [0, 1) with `open_top`); empty if
/// nothing is.
std::string unit_problem(double value, bool open_top = false) {
  if (value >= 0.0 && (open_top ? value < 1.0 : value <= 1.0)) return {};
  return std::string("must be in [0, 1") + (open_top ? ")" : "]") + ", got " + shown(value);
}

std::string cutoff_problem(double cutoff) {
  if (cutoff >= 0.0 && cutoff <= SarsaLambda::max_trace_cutoff) return {};
  return "must be in [0, 1e-4], got " + shown(cutoff);
}

std::string finite_problem(double value) {
  if (std::isfinite(value)) return {};
  return "must be finite, got " + shown(value);
}

std::string setting(const char* field) {
  return std::string("SarsaLambdaParameters::") + field;
}

/// A parameters object comes from settings (a user's choice): a bad value is a SettingsError.
void require_setting(const char* field, const std::string& problem) {
  if (!problem.empty()) throw SettingsError(setting(field), problem);
}

/// A setter's argument comes from the calling program: a bad value is a programming error.
void require_argument(const char* field, const std::string& problem) {
  if (!problem.empty()) throw std::invalid_argument(setting(field) + " " + problem);
}

const SarsaLambdaParameters& validated(const SarsaLambdaParameters& parameters) {
  validate(parameters);
  return parameters;
}

}  // namespace

void validate(const SarsaLambdaParameters& p) {
  require_setting("learning_rate", unit_problem(p.learning_rate));
  require_setting("epsilon", unit_problem(p.epsilon));
  require_setting("discount", unit_problem(p.discount, true));
  require_setting("trace_decay", unit_problem(p.trace_decay));
  require_setting("trace_cutoff", cutoff_problem(p.trace_cutoff));
  require_setting("initial_q", finite_problem(p.initial_q));
}

SarsaLambda::SarsaLambda(std::size_t num_states, std::size_t num_actions,
                         const SarsaLambdaParameters& parameters)
    : parameters_(validated(parameters)),
      q_(num_states, num_actions, parameters.initial_q),
      traces_(num_states * num_actions, 0.0, 0.0),
      skip_zero_steps_(!(parameters_.initial_q == 0.0 && std::signbit(parameters_.initial_q))) {
  rebuild_traces();
}

void SarsaLambda::set_learning_rate(double mu) {
  require_argument("learning_rate", unit_problem(mu));
  parameters_.learning_rate = mu;
}

void SarsaLambda::set_discount(double gamma) {
  require_argument("discount", unit_problem(gamma, true));
  parameters_.discount = gamma;
  rebuild_traces();
}

void SarsaLambda::set_trace_decay(double lambda) {
  require_argument("trace_decay", unit_problem(lambda));
  parameters_.trace_decay = lambda;
  rebuild_traces();
}

void SarsaLambda::set_epsilon(double epsilon) {
  require_argument("epsilon", unit_problem(epsilon));
  parameters_.epsilon = epsilon;
}

void SarsaLambda::set_trace_cutoff(double cutoff) {
  require_argument("trace_cutoff", cutoff_problem(cutoff));
  parameters_.trace_cutoff = cutoff;
  rebuild_traces();
}

void SarsaLambda::rebuild_traces() {
  traces_ = ReplacingTraces(q_.num_entries(), parameters_.discount * parameters_.trace_decay,
                            parameters_.trace_cutoff);
}

}  // namespace rmdp::learn
