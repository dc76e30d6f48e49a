#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/environment.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::model {

/// The Environment (Gymnasium reset/step) of a compiled TabularRmdp: samples b0 and T, pays
/// r_t = R(s_{t+1}) + R(s_t, a_t, s_{t+1}), terminates on entering G or a terminal state and
/// truncates after H steps.
///
/// The model is shared read-only; each environment owns its generator and current state, so one
/// model can serve many concurrent runs.
class TabularEnvironment {
 public:
  explicit TabularEnvironment(const TabularRmdp& model, std::uint64_t seed = 0);
  /// The environment keeps a reference to the model: a temporary would dangle.
  TabularEnvironment(TabularRmdp&&, std::uint64_t = 0) = delete;

  std::size_t num_states() const { return model_->num_states(); }
  std::size_t num_actions() const { return model_->num_actions(); }
  /// A^s; empty for goal and terminal states (the episode has ended there).
  std::span<const ActionId> allowed_actions(StateId s) const {
    if (model_->is_terminal(s)) return {};
    return model_->allowed_actions(s);
  }

  StateId reset(std::uint64_t seed);
  StateId reset();
  /// Applies a in the current state; throws std::invalid_argument when a is not in A^s.
  StepResult step(ActionId a) {
    const std::span<const Outcome> outcomes = model_->step_outcomes(state_, a);
    // A deterministic step is inline and draws nothing; a stochastic one draws one uniform_real.
    if (outcomes.size() != 1) [[unlikely]]
      return sample_step(a, outcomes);
    return enter(outcomes[0]);
  }

  /// For a learner that runs an episode's steps itself (SarsaLambda over a compiled model): the
  /// outcome step(a) enters from state s when s is the current state, drawn exactly as step()
  /// draws it (nothing for a single outcome; else one uniform_real u from this environment's
  /// generator, the first outcome with u < T(s, a, s') after the probabilities before it are taken
  /// off u, the last one should rounding leave u past them all). Enters nothing: the learner moves
  /// the environment with set_position. Throws std::invalid_argument when a is not in A^s.
  const Outcome& draw_outcome(StateId s, ActionId a) {
    const std::span<const Outcome> outcomes = model_->step_outcomes(s, a);
    if (outcomes.size() == 1) [[likely]]
      return outcomes[0];
    const std::size_t last = outcomes.size() - 1;  // wraps for no outcome
    if (last < 4) {
      // Two to four outcomes, with no branch on u (a stochastic step's outcome is not predictable,
      // so a branch on it would mispredict): bit i says that u, less the probabilities before
      // outcome i, is below outcome i's (the walk's subtractions and comparisons, each made); the
      // last outcome is the one the walk returns when no earlier one is hit.
      const Outcome* o = outcomes.data();
      double u = uniform_real(rng_);
      unsigned hits = 1u << last;
      for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t k = i < last ? i : last;
        hits |= (static_cast<unsigned>(i < last) & static_cast<unsigned>(u < o[k].probability))
                << i;
        u -= o[k].probability;
      }
      return o[std::countr_zero(hits)];
    }
    return draw_outcome_walk(s, a, outcomes);
  }
  /// Where a learner that drew its steps with draw_outcome has taken the episode: `steps` steps
  /// since reset(), now in `state` (what the same steps through step() would have left).
  void set_position(StateId state, std::size_t steps) {
    state_ = state;
    steps_ = steps;
  }

  /// Truncates episodes after `horizon` steps instead of the model's H.
  /// Throws std::invalid_argument when horizon is 0.
  void set_horizon(std::size_t horizon);
  std::size_t horizon() const { return horizon_; }
  StateId state() const { return state_; }
  std::size_t steps() const { return steps_; }
  const TabularRmdp& model() const { return *model_; }

 private:
  /// The number of CDF entries of b0 at most u (std::upper_bound over initial_cdf_).
  std::size_t first_above(double u) const;
  /// step() with several outcomes (one draw), or none (throws: a is not allowed).
  StepResult sample_step(ActionId a, std::span<const Outcome> outcomes);
  /// draw_outcome with more than four outcomes (the walk of sample_step), or none (throws).
  const Outcome& draw_outcome_walk(StateId s, ActionId a, std::span<const Outcome> outcomes);
  StepResult enter(const Outcome& o) {
    state_ = o.state;
    ++steps_;
    const bool terminated = model_->is_terminal(state_);
    return {state_, o.reward, terminated, !terminated && steps_ >= horizon_,
            terminated && !model_->is_goal(state_)};
  }

  const TabularRmdp* model_;
  Rng rng_;
  std::vector<double> initial_cdf_;
  StateId state_ = 0;
  std::size_t steps_ = 0;
  std::size_t horizon_ = 0;
};

static_assert(Environment<TabularEnvironment>);

}  // namespace rmdp::model
