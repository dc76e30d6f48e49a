#pragma once
// Algorithm 3 (passive abstraction): Q_ab learned from a concrete learner's experience.

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/learn/eligibility_traces.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::agents {

/// Passive abstraction (Algorithm 3): observes the experience <s_t, a_t, r_t, s_t+1, a_t+1> of a
/// concrete learner, translates it to <sigma_t, alpha_t, r_t, sigma_t+1, alpha_t+1> through the
/// abstraction and runs one Sarsa(lambda) step (Algorithm 1's update) on Q_ab with its own traces
/// eta_ab. It never acts.
///
/// Its traces are Sarsa(lambda)'s ReplacingTraces over the (sigma, alpha) pairs, with the same
/// cut-off.
/// Keeps a reference to the abstraction, which must outlive it.
class PassiveAbstraction {
 public:
  /// The abstract level's Sarsa(lambda) parameters (mu, gamma, lambda, trace cut-off, Q_0);
  /// throws rmdp::SettingsError naming one out of range (learn::validate).
  PassiveAbstraction(const abstraction::Abstraction& abstraction,
                     const learn::SarsaLambdaParameters& parameters);
  PassiveAbstraction(abstraction::Abstraction&&, const learn::SarsaLambdaParameters&) = delete;

  /// (Re)initialises eta_ab with 0.
  void begin_episode() { traces_.clear(); }
  /// One step of Algorithm 3; `terminal` means s' ends the episode in a goal (Q_ab(sigma', .) is
  /// taken as 0 and next_action is ignored). Returns delta_t.
  double observe(StateId s, ActionId a, double reward, StateId next, ActionId next_action,
                 bool terminal) {
    return observe_abstract(abstraction_->sigma_of(s), abstraction_->alpha_of(s, a), reward,
                            abstraction_->sigma_of(next),
                            terminal ? 0 : abstraction_->alpha_of(next, next_action), terminal);
  }
  /// The same step on the translated experience <sigma, alpha, r, sigma', alpha'> (for a caller
  /// that carries the translation from one step to the next).
  double observe_abstract(abstraction::AbstractStateId sigma, abstraction::AbstractActionId alpha,
                          double reward, abstraction::AbstractStateId next_sigma,
                          abstraction::AbstractActionId next_alpha, bool terminal) {
    const double target =
        terminal ? reward : reward + parameters_.discount * q_(next_sigma, next_alpha);
    const double delta = target - q_(sigma, alpha);
    traces_.visit(q_.index(sigma, alpha));
    traces_.add_to(q_.data(), parameters_.learning_rate * delta);
    return delta;
  }

  const learn::QFunction& q() const { return q_; }
  const learn::SarsaLambdaParameters& parameters() const { return parameters_; }
  const abstraction::Abstraction& abstraction() const { return *abstraction_; }

 private:
  const abstraction::Abstraction* abstraction_;
  learn::SarsaLambdaParameters parameters_;
  learn::QFunction q_;
  learn::ReplacingTraces traces_;
};

}  // namespace rmdp::agents
