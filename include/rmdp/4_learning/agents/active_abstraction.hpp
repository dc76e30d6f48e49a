#pragma once
// Algorithm 2 (active abstraction): Sarsa(lambda) over (sigma, alpha), acting through grounding.

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::agents {

/// Active abstraction (Algorithm 2): Sarsa(lambda) of Algorithm 1, unchanged, run over the
/// abstract level — an AbstractEnvironment whose states are sigma and whose actions are alpha,
/// chosen epsilon-greedily among the abstract actions of sigma and applied as
/// a = grounding(alpha, s) (Section 3.2, with the fallback of Section 5.1).
///
/// Keeps a reference to the abstraction, which must outlive it.
class ActiveAbstraction {
 public:
  ActiveAbstraction(const abstraction::Abstraction& abstraction,
                    const learn::SarsaLambdaParameters& parameters);
  ActiveAbstraction(abstraction::Abstraction&&, const learn::SarsaLambdaParameters&) = delete;

  /// One episode of Algorithm 2 in `env` (its abstraction must be this one's), drawing the
  /// epsilon-greedy choices from `rng` (grounding draws from the environment's own generator).
  template <model::Environment Env>
  EpisodeStatistics run_episode(abstraction::AbstractEnvironment<Env>& env, Rng& rng) {
    const abstraction::GroundingStatistics before = env.statistics();
    const learn::EpisodeRecord record = learner_.run_episode(env, rng);
    EpisodeStatistics statistics;
    statistics.policy = PolicyKind::abstract;
    statistics.steps = record.steps;
    statistics.total_reward = record.total_reward;
    statistics.discounted_return = record.discounted_return;
    statistics.goal_reached = record.goal_reached;
    statistics.truncated = record.truncated;
    statistics.groundings = env.statistics().instantiated - before.instantiated;
    statistics.grounding_fallbacks = env.statistics().fallbacks - before.fallbacks;
    return statistics;
  }

  const learn::QFunction& q() const { return learner_.q(); }
  const learn::SarsaLambda& learner() const { return learner_; }
  const abstraction::Abstraction& abstraction() const { return *abstraction_; }

 private:
  const abstraction::Abstraction* abstraction_;
  learn::SarsaLambda learner_;
};

}  // namespace rmdp::agents
