#pragma once
// The abstract level as a model::Environment over (sigma, alpha), wrapping a concrete environment:
// what a learner needs to run Algorithm 2 (active abstraction) without knowing it is abstract.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

namespace rmdp::abstraction {

/// Which abstract actions allowed_actions(sigma) offers.
enum class AbstractActionSet {
  /// The abstract actions of sigma: instantiable in at least one (non-goal) member of S_sigma.
  /// A function of sigma alone, as the Environment concept expects, and the paper's choice
  /// (Section 5.1: a fixed set of abstract actions per abstract state, grounding falls back to a
  /// random allowed action when the chosen one cannot be instantiated in the current s). Default.
  sigma_members,
  /// Only the abstract actions instantiable in the current ground state, so grounding never falls
  /// back. For the current sigma this depends on the hidden ground state: valid for learners that
  /// query allowed_actions only for the state just observed (SarsaLambda::run_episode does).
  current_state,
};

/// How often each case of the grounding rule happened (the learning statistics of Section 5.1).
struct GroundingStatistics {
  std::size_t instantiated = 0;  ///< a drawn from A_alpha ∩ A^s
  std::size_t fallbacks = 0;     ///< A_alpha ∩ A^s empty: a drawn from A^s
  std::size_t total() const { return instantiated + fallbacks; }
};

/// model::Environment over abstract states and actions: num_states() = |S_ab|, num_actions() =
/// |A_ab|; reset() and step(alpha) return sigma ids. step(alpha) grounds alpha in the current
/// ground state with Abstraction::grounding (its own generator, seeded from reset(seed)), applies
/// the ground action to the wrapped environment, and returns sigma(s') with the concrete reward,
/// termination and truncation. The wrapped environment's state ids must be the abstraction's
/// model's (a TabularEnvironment over that model, or a simulator numbering states alike).
///
/// With linked abstract actions (ActionVariables::linked) nothing changes here: the alpha offered
/// are sigma-relative names, and grounding draws from the a of A^s whose linked alpha in s is
/// alpha.
///
/// When the ground state has no allowed action (a goal: the episode is over), allowed_actions of
/// its sigma is empty whatever the set mode, as the Environment concept requires.
/// Keeps references to the abstraction and the concrete environment, which must outlive it.
template <model::Environment Env>
class AbstractEnvironment {
 public:
  /// Throws std::invalid_argument when the environment's sizes are not the model's.
  AbstractEnvironment(const Abstraction& abstraction, Env& concrete, std::uint64_t seed = 0,
                      AbstractActionSet actions = AbstractActionSet::sigma_members)
      : abstraction_(&abstraction),
        concrete_(&concrete),
        rng_(grounding_seed(seed)),
        mode_(actions) {
    if (concrete.num_states() != abstraction.num_states() ||
        concrete.num_actions() != abstraction.num_actions())
      throw std::invalid_argument(
          "AbstractEnvironment: the environment has " + std::to_string(concrete.num_states()) +
          " states and " + std::to_string(concrete.num_actions()) +
          " actions, the abstraction's model " + std::to_string(abstraction.num_states()) +
          " and " + std::to_string(abstraction.num_actions()));
  }
  AbstractEnvironment(const Abstraction&&, Env&, std::uint64_t = 0,
                      AbstractActionSet = {}) = delete;

  std::size_t num_states() const { return abstraction_->num_abstract_states(); }
  std::size_t num_actions() const { return abstraction_->num_abstract_actions(); }

  std::span<const ActionId> allowed_actions(StateId sigma) const {
    if (started_ && sigma == abstraction_->sigma_of(ground_)) {
      if (concrete_->allowed_actions(ground_).empty()) return {};
      if (mode_ == AbstractActionSet::current_state)
        return abstraction_->instantiable_actions(ground_);
    }
    return abstraction_->abstract_actions(sigma);
  }

  /// Reseeds the wrapped environment with `seed` and the grounding generator with a seed derived
  /// from it (derive_seed(seed, 1)), then starts an episode.
  StateId reset(std::uint64_t seed) {
    rng_.seed(grounding_seed(seed));
    return enter(concrete_->reset(seed));
  }
  StateId reset() { return enter(concrete_->reset()); }

  /// Grounds alpha in the current ground state and applies it. Throws std::invalid_argument when
  /// alpha is out of range or the ground state has no allowed action.
  model::StepResult step(ActionId alpha) {
    if (!started_) throw std::invalid_argument("AbstractEnvironment::step before reset");
    if (concrete_->allowed_actions(ground_).empty())
      throw std::invalid_argument(
          "AbstractEnvironment::step: the episode is over (no allowed action)");
    last_ = abstraction_->grounding(alpha, ground_, rng_);
    ++(last_.fallback() ? statistics_.fallbacks : statistics_.instantiated);
    model::StepResult r = concrete_->step(last_.action);
    r.state = enter(r.state);
    return r;
  }

  /// The current ground state s (sigma = sigma_of(s)).
  StateId ground_state() const { return ground_; }
  /// The last grounding: the ground action applied and its case.
  const Grounding& last_grounding() const { return last_; }
  const GroundingStatistics& statistics() const { return statistics_; }
  void reset_statistics() { statistics_ = {}; }
  AbstractActionSet action_set() const { return mode_; }
  const Abstraction& abstraction() const { return *abstraction_; }
  Env& concrete() { return *concrete_; }
  const Env& concrete() const { return *concrete_; }

 private:
  static std::uint64_t grounding_seed(std::uint64_t seed) { return derive_seed(seed, 1); }
  StateId enter(StateId s) {
    ground_ = s;
    started_ = true;
    return abstraction_->sigma_of(s);
  }

  const Abstraction* abstraction_;
  Env* concrete_;
  Rng rng_;
  AbstractActionSet mode_;
  StateId ground_ = 0;
  bool started_ = false;
  Grounding last_;
  GroundingStatistics statistics_;
};

}  // namespace rmdp::abstraction
