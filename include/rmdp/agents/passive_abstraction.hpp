#pragma once
// Algorithm 3 (passive abstraction): Q_ab learned from a concrete learner's experience.

#include "rmdp/abstraction/abstraction.hpp"
#include "rmdp/core/ids.hpp"
#include "rmdp/learn/sarsa_lambda.hpp"

namespace rmdp::agents {

/// Passive abstraction (Algorithm 3): observes the experience <s_t, a_t, r_t, s_t+1, a_t+1> of a
/// concrete learner, translates it to <sigma_t, alpha_t, r_t, sigma_t+1, alpha_t+1> through the
/// abstraction and runs one Sarsa(lambda) step on Q_ab with its own traces eta_ab. It never acts.
///
/// Keeps a reference to the abstraction, which must outlive it.
class PassiveAbstraction {
 public:
  /// The abstract level's Sarsa(lambda) parameters (mu, gamma, lambda, trace cut-off, Q_0).
  PassiveAbstraction(const abstraction::Abstraction& abstraction, const learn::SarsaLambdaParameters& parameters);
  PassiveAbstraction(abstraction::Abstraction&&, const learn::SarsaLambdaParameters&) = delete;

  /// (Re)initialises eta_ab with 0.
  void begin_episode() { learner_.begin_episode(); }
  /// One step of Algorithm 3; `terminal` as in SarsaLambda::update (next_action is then ignored).
  void observe(core::StateId s, core::ActionId a, double reward, core::StateId next, core::ActionId next_action,
               bool terminal) {
    const abstraction::AbstractStateId sigma = abstraction_->sigma_of(s);
    const abstraction::AbstractStateId next_sigma = abstraction_->sigma_of(next);
    learner_.update(sigma, abstraction_->alpha_of(s, a), reward, next_sigma,
                    terminal ? 0 : abstraction_->alpha_of(next, next_action), terminal);
  }

  const learn::QFunction& q() const { return learner_.q(); }
  const learn::SarsaLambda& learner() const { return learner_; }
  const abstraction::Abstraction& abstraction() const { return *abstraction_; }

 private:
  const abstraction::Abstraction* abstraction_;
  learn::SarsaLambda learner_;
};

}  // namespace rmdp::agents
