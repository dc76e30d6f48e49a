#pragma once
// Algorithm 4 (S2L-RL): simultaneous concrete and abstract Sarsa(lambda), with the policy of each
// episode chosen by softmax among pi_c, pi_ab and the past abstract policies.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/4_learning/agents/passive_abstraction.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/4_learning/agents/policy_selector.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::agents {

/// The paper's tau0 (Section 5.2): 10 when past policies are reused (they, already built, are
/// preferred at first), 0 without (pi_c and pi_ab start equally likely).
constexpr double paper_initial_temperature(bool reuses_past_policies) {
  return reuses_past_policies ? 10.0 : 0.0;
}

/// Parameters of S2L-RL; the defaults are the paper's (Section 5.2).
struct S2lParameters {
  /// mu, gamma, lambda, epsilon, trace cut-off and Q_0 of both levels.
  learn::SarsaLambdaParameters sarsa;
  /// tau0; nullopt = the paper's, paper_initial_temperature(past policies are given).
  std::optional<double> initial_temperature;
  double temperature_step = 0.05;  ///< delta_tau

  /// tau0 of an S2L-RL learner given `past_policies` past policies.
  double initial_temperature_for(std::size_t past_policies) const {
    return initial_temperature.value_or(paper_initial_temperature(past_policies != 0));
  }
};

/// S2L-RL, Algorithm 4. Policies are numbered as the paper's W_j: 0 = pi_c (greedy in Q), 1 = pi_ab
/// (greedy in Q_ab, grounded), 2.. = the past abstract policies in the order given. Each episode:
/// select j with probability e^{tau W_j} / sum_p e^{tau W_p}; follow it for the whole episode
/// epsilon-greedily (with probability epsilon a uniformly random allowed concrete action, else
/// policy j's greedy action — ties uniform, abstract actions grounded by grounding(alpha, s) of
/// Section 3.2, a past policy's unknown sigma answered by a uniformly random allowed action);
/// update Q by Sarsa(lambda) on every step, and Q_ab by passive abstraction (Algorithm 3) only
/// when j = 0; then W_j <- the mean discounted return of j's episodes and tau <- tau + delta_tau.
/// docs/algorithms.md records how each ambiguous sentence of the paper is read.
///
/// Draws per episode: one uniform_real (the selection), then per step the exploration coin and
/// the chosen policy's draws (EpsilonGreedyPolicy's protocol for j = 0, so that following pi_c
/// alone reproduces SarsaLambda::run_episode bit for bit; for an abstract policy the greedy tie
/// break, then one uniform_index over A_alpha ∩ A^s — none when it holds one action — or over A^s).
///
/// Keeps a reference to the abstraction (and through it to the model), which must outlive it.
class S2lRl {
 public:
  /// Throws rmdp::SettingsError naming a bad parameter, std::invalid_argument on a past policy
  /// over another number of sigma.
  S2lRl(const abstraction::Abstraction& abstraction, const S2lParameters& parameters,
        std::vector<PastPolicy> past_policies = {});
  S2lRl(abstraction::Abstraction&&, const S2lParameters&, std::vector<PastPolicy> = {}) = delete;

  std::size_t num_policies() const { return 2 + past_.size(); }
  /// One episode of Algorithm 4 in `env`, a concrete environment over the abstraction's model.
  template <model::Environment Env>
  EpisodeStatistics run_episode(Env& env, Rng& rng) {
    const std::size_t j = selector_.select(rng);
    EpisodeStatistics statistics = run_episode_following(env, j, rng);
    selector_.record(j, statistics.discounted_return);
    return statistics;
  }
  /// One episode following policy j without selecting it and without touching W or tau. With
  /// j = 0 this is Sarsa(lambda) (Algorithm 1) observed by passive abstraction (Algorithm 3): the
  /// Abs-passive learner of the paper's Figure 1.
  template <model::Environment Env>
  EpisodeStatistics run_episode_following(Env& env, std::size_t j, Rng& rng);

  const learn::SarsaLambda& concrete() const { return concrete_; }
  const PassiveAbstraction& abstract_level() const { return passive_; }
  const PolicySelector& selector() const { return selector_; }
  std::span<const PastPolicy> past_policies() const { return past_; }
  const abstraction::Abstraction& abstraction() const { return *abstraction_; }
  static PolicyKind kind(std::size_t j) {
    return j == 0 ? PolicyKind::concrete : j == 1 ? PolicyKind::abstract : PolicyKind::past;
  }

 private:
  /// How an action was chosen, counted in the statistics once the action is applied (the
  /// a_{t+1} chosen at truncation never is).
  enum class Choice : std::uint8_t { direct, grounded, grounding_fallback, absent_fallback };
  struct Decision {
    ActionId action;
    Choice choice;
  };
  Decision act(const learn::EpsilonGreedyPolicy& behaviour, std::size_t j, StateId s,
               std::span<const ActionId> allowed, Rng& rng) const;
  Decision ground(abstraction::AbstractActionId alpha, StateId s, Rng& rng) const;
  template <bool FollowsConcrete, model::Environment Env>
  EpisodeStatistics run_loop(Env& env, std::size_t j, Rng& rng);
  static void count(Choice choice, EpisodeStatistics& statistics) {
    switch (choice) {
      case Choice::direct:
        break;
      case Choice::grounded:
        ++statistics.groundings;
        break;
      case Choice::grounding_fallback:
        ++statistics.grounding_fallbacks;
        break;
      case Choice::absent_fallback:
        ++statistics.absent_fallbacks;
        break;
    }
  }

  const abstraction::Abstraction* abstraction_;
  learn::SarsaLambda concrete_;
  PassiveAbstraction passive_;
  std::vector<PastPolicy> past_;
  PolicySelector selector_;
};

inline S2lRl::Decision S2lRl::ground(abstraction::AbstractActionId alpha, StateId s,
                                     Rng& rng) const {
  // Abstraction::grounding's rule, inline and without its range checks (alpha comes from this
  // task's abstraction, s is a non-goal state with allowed actions); a single candidate is taken
  // without a draw (common: an alpha usually has one instance in s).
  const std::span<const ActionId> candidates = abstraction_->allowed_ground_actions(s, alpha);
  if (candidates.size() == 1) return {candidates[0], Choice::grounded};
  if (!candidates.empty())
    return {candidates[uniform_index(rng, candidates.size())], Choice::grounded};
  const std::span<const ActionId> allowed = abstraction_->model().allowed_actions(s);
  return {allowed[uniform_index(rng, allowed.size())], Choice::grounding_fallback};
}

inline S2lRl::Decision S2lRl::act(const learn::EpsilonGreedyPolicy& behaviour, std::size_t j,
                                  StateId s, std::span<const ActionId> allowed, Rng& rng) const {
  if (j == 0) return {behaviour.sample(s, allowed, rng), Choice::direct};
  if (behaviour.explores(rng)) return {allowed[uniform_index(rng, allowed.size())], Choice::direct};
  const abstraction::AbstractStateId sigma = abstraction_->sigma_of(s);
  if (j == 1) {
    const std::span<const abstraction::AbstractActionId> alphas =
        abstraction_->abstract_actions(sigma);
    return ground(learn::sample_argmax(passive_.q().row(sigma), alphas, rng), s, rng);
  }
  const PastPolicy& past = past_[j - 2];
  if (!past.knows(sigma))
    return {allowed[uniform_index(rng, allowed.size())], Choice::absent_fallback};
  const std::span<const abstraction::AbstractActionId> best = past.greedy(sigma);
  return ground(best.size() == 1 ? best[0] : best[uniform_index(rng, best.size())], s, rng);
}

template <model::Environment Env>
EpisodeStatistics S2lRl::run_episode_following(Env& env, std::size_t j, Rng& rng) {
  if (j >= num_policies())
    throw std::invalid_argument("S2lRl: policy " + std::to_string(j) + " does not exist (" +
                                std::to_string(num_policies()) + " policies)");
  return j == 0 ? run_loop<true>(env, 0, rng) : run_loop<false>(env, j, rng);
}

template <bool FollowsConcrete, model::Environment Env>
EpisodeStatistics S2lRl::run_loop(Env& env, std::size_t j, Rng& rng) {
  // Two instantiations: following pi_c (epsilon-greedy in Q, Q_ab updated passively — the common
  // case once W_0 dominates) and following an abstract policy (Q only), each without the other's
  // branches in its inner loop.
  EpisodeStatistics statistics;
  statistics.policy = kind(j);
  statistics.past_index = j >= 2 ? j - 2 : 0;
  concrete_.begin_episode();
  if constexpr (FollowsConcrete) passive_.begin_episode();

  StateId s = env.reset();
  std::span<const ActionId> allowed = env.allowed_actions(s);
  if (allowed.empty()) {
    statistics.goal_reached = true;
    return statistics;
  }
  const learn::EpsilonGreedyPolicy behaviour = concrete_.behaviour_policy();
  Decision a = FollowsConcrete ? Decision{behaviour.sample(s, allowed, rng), Choice::direct}
                               : act(behaviour, j, s, allowed, rng);
  [[maybe_unused]] abstraction::AbstractStateId sigma = abstraction_->sigma_of(s);
  [[maybe_unused]] abstraction::AbstractActionId alpha =
      FollowsConcrete ? abstraction_->alpha_of(s, a.action) : 0;
  const double gamma = concrete_.parameters().discount;
  double discount_power = 1.0;
  for (;;) {
    const model::StepResult step = env.step(a.action);
    if constexpr (!FollowsConcrete) count(a.choice, statistics);
    ++statistics.steps;
    statistics.total_reward += step.reward;
    statistics.discounted_return += discount_power * step.reward;
    discount_power *= gamma;
    const std::span<const ActionId> next_allowed = env.allowed_actions(step.state);
    if (step.terminated || next_allowed.empty()) {
      concrete_.update(s, a.action, step.reward, step.state, 0, true);
      if constexpr (FollowsConcrete)
        passive_.observe_abstract(sigma, alpha, step.reward, abstraction_->sigma_of(step.state), 0,
                                  true);
      statistics.goal_reached = step.terminated && !step.not_goal;
      return statistics;
    }
    const Decision next =
        FollowsConcrete ? Decision{behaviour.sample(step.state, next_allowed, rng), Choice::direct}
                        : act(behaviour, j, step.state, next_allowed, rng);
    concrete_.update(s, a.action, step.reward, step.state, next.action, false);
    if constexpr (FollowsConcrete) {
      const abstraction::AbstractStateId next_sigma = abstraction_->sigma_of(step.state);
      const abstraction::AbstractActionId next_alpha =
          abstraction_->alpha_of(step.state, next.action);
      passive_.observe_abstract(sigma, alpha, step.reward, next_sigma, next_alpha, false);
      sigma = next_sigma;
      alpha = next_alpha;
    }
    if (step.truncated) {
      statistics.truncated = true;
      return statistics;
    }
    s = step.state;
    a = next;
  }
}

}  // namespace rmdp::agents
