#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/prefetch.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/state_description.hpp"

namespace rmdp::model {

/// Plain data of a compiled RMDP, in compressed-sparse-row form. Handed from a compiler (the DSL,
/// a C++ generator, a JSON import) to the TabularRmdp constructor, which validates it.
///
/// Pairs: the allowed actions of state s are pair_action[pair_offset[s] .. pair_offset[s+1]), and
/// pair p = (s, a) has outcomes outcome_*[outcome_offset[p] .. outcome_offset[p+1]).
struct TabularRmdpData {
  std::shared_ptr<const HerbrandBase> state_atoms;   ///< HB_{P_S u C}
  std::shared_ptr<const HerbrandBase> action_atoms;  ///< HB_{P_A u C}

  std::vector<StateDescription> state_descriptions;  ///< one per state; distinct
  std::vector<AtomId> action_descriptions;           ///< one atom of action_atoms per ground action

  std::vector<std::size_t> pair_offset;     ///< size |S|+1
  std::vector<ActionId> pair_action;        ///< A^s, increasing within a state
  std::vector<std::size_t> outcome_offset;  ///< size (number of pairs)+1
  std::vector<StateId> outcome_state;
  std::vector<double> outcome_probability;
  /// Optional R(s, a, s') per outcome; empty when the model only has R(s).
  std::vector<double> outcome_reward;

  std::vector<double> state_reward;  ///< R(s), paid on entering s (see docs/model.md)
  std::vector<bool> goal;            ///< G, absorbing: the episode ends on entry
  /// Terminal states that are not goals (a crash, fuel run out): absorbing, the episode ends on
  /// entry without reaching G. Empty when the model has none; else one per state.
  std::vector<bool> terminal;
  std::vector<double> initial;  ///< b0
  double discount = 0.95;       ///< gamma in [0, 1)
  std::size_t horizon = 500;    ///< H >= 1, the maximum number of steps of an episode
};

/// Appends the outcome (next, probability, reward) of the pair (s, a) whose outcomes start at
/// `row_begin` in d's CSR arrays. An outcome to the same next state as the one just before it is
/// merged into it (probabilities added in the order given); with `per_transition`, the reward is
/// stored too, and two different rewards for one next state throw ModelError.
void append_outcome(TabularRmdpData& d, std::size_t row_begin, StateId s, ActionId a, StateId next,
                    double probability, double reward, bool per_transition);

/// One possible next state of a (s, a) pair with its probability T(s, a, s') and the reward of that
/// transition r = R(s') + R(s, a, s').
struct Outcome {
  StateId state;
  double probability;
  double reward;
};

/// The compiled relational MDP <Sigma, S, A, T, R, G, b0> of Section 2 with discount gamma and
/// horizon H: states with their ground descriptions, ground actions, A^s, T in CSR form.
///
/// The constructor validates the definition and throws ModelError naming the state, the action and
/// the numbers: probabilities in [0, 1], each (s, a) row summing to 1 within 1e-9, goal states
/// absorbing (no action, or only self-loops of probability 1), terminal states likewise, every
/// other state with an allowed action, b0 a distribution, gamma in [0, 1). The model is immutable
/// and safe to share across threads.
class TabularRmdp {
 public:
  static constexpr double probability_tolerance = 1e-9;

  /// Validates `data`, then keeps it in a compact form (32-bit offsets, each outcome once): at most
  /// 2^32 - 2 pairs and as many outcomes (ModelError beyond).
  explicit TabularRmdp(TabularRmdpData data);

  std::size_t num_states() const { return descriptions_.size(); }
  std::size_t num_actions() const { return action_descriptions_.size(); }
  /// Number of (s, a) pairs with a in A^s.
  std::size_t num_pairs() const { return pair_action_.size(); }
  std::size_t num_transitions() const { return outcomes_.size(); }

  /// A^s as stored (goal states may keep self-loop actions; TabularEnvironment exposes none there).
  std::span<const ActionId> allowed_actions(StateId s) const {
    return {pair_action_.data() + pair_offset_[s], pair_offset_[s + 1] - pair_offset_[s]};
  }
  /// Index of the first pair of state s; pair (s, k-th allowed action) is pair_begin(s) + k.
  std::size_t pair_begin(StateId s) const { return pair_offset_[s]; }
  /// Pair index of (s, a), or num_pairs() when a is not allowed in s. Branch-free count of the
  /// allowed actions below a (A^s is increasing and short), inline for the environment's step.
  std::size_t pair_index(StateId s, ActionId a) const {
    if (!table_.empty()) {
      if (a >= num_actions()) return num_pairs();
      const Cell c = table_[s * num_actions() + a];
      return c.pair == Cell::none ? num_pairs() : pair_offset_[s] + c.pair;
    }
    const auto allowed = allowed_actions(s);
    std::size_t k = 0;
    for (const ActionId b : allowed) k += b < a;
    if (k == allowed.size() || allowed[k] != a) return num_pairs();
    return pair_begin(s) + k;
  }
  /// The outcomes an environment step from s with a can have: outcomes(pair_index(s, a)), and
  /// empty when a is not in A^s or s is terminal (the episode has ended there). One load from a
  /// dense (s, a) table when the model has one (see pair_index), so that a deterministic step is
  /// two dependent loads.
  std::span<const Outcome> step_outcomes(StateId s, ActionId a) const {
    if (!table_.empty()) {
      if (a >= num_actions()) return {};
      const Cell c = table_[s * num_actions() + a];
      return {outcomes_.data() + c.first, c.count};
    }
    const std::size_t pair = pair_index(s, a);
    if (pair == num_pairs() || is_terminal(s)) return {};
    return outcomes(pair);
  }
  /// A hint, with no effect on any value: step_outcomes(s, a) will soon be read for some a (a
  /// learner calls it as soon as it knows the next state, before it chooses the action), so start
  /// loading what that reads: the dense row of s (or its pairs and their outcome offsets) and up
  /// to 512 bytes of the outcomes of s. On a model larger than the caches these loads form the
  /// chain of misses of a step; issued early, they overlap the learner's own.
  void prefetch_steps(StateId s) const {
    const std::uint32_t begin = pair_offset_[s], end = pair_offset_[s + 1];
    if (begin == end) return;  // no action: nothing to step
    if (!table_.empty()) {
      const Cell* row = table_.data() + static_cast<std::size_t>(s) * num_actions();
      prefetch_line(row);
      prefetch_line(row + num_actions() - 1);
    } else {
      prefetch_line(pair_action_.data() + begin);
      prefetch_line(outcome_offset_.data() + begin);
      prefetch_line(outcome_offset_.data() + end);
    }
    const std::uint32_t first = outcome_offset_[begin];
    const std::uint32_t count =
        std::min<std::uint32_t>(outcome_offset_[end] - first, 512 / sizeof(Outcome));
    const Outcome* o = outcomes_.data() + first;
    for (std::uint32_t k = 0; k < count; k += 64 / sizeof(Outcome)) prefetch_line(o + k);
    prefetch_line(o + count - 1);
  }
  /// Outcomes of pair p, next states in increasing order.
  std::span<const Outcome> outcomes(std::size_t pair) const {
    return {outcomes_.data() + outcome_offset_[pair],
            outcome_offset_[pair + 1] - outcome_offset_[pair]};
  }

  /// The compact arrays themselves, read-only, for views that copy nothing (numpy arrays of the
  /// Python bindings). A^s is pair_actions()[pair_offsets()[s] .. pair_offsets()[s+1]), and pair
  /// p has the outcomes outcome_table()[outcome_offsets()[p] .. outcome_offsets()[p+1]). Valid
  /// while the model lives.
  std::span<const std::uint32_t> pair_offsets() const { return pair_offset_; }
  std::span<const ActionId> pair_actions() const { return pair_action_; }
  std::span<const std::uint32_t> outcome_offsets() const { return outcome_offset_; }
  std::span<const Outcome> outcome_table() const { return outcomes_; }
  /// R(s) for every state.
  std::span<const double> state_rewards() const { return state_reward_; }
  /// Per state: 1 when it is in G, else 0.
  std::span<const std::uint8_t> goal_flags() const { return goal_; }
  /// Per state: 1 when the episode ends on entering it (a goal or a terminal state), else 0.
  std::span<const std::uint8_t> end_flags() const { return end_; }

  double state_reward(StateId s) const { return state_reward_[s]; }
  bool has_transition_rewards() const { return has_transition_rewards_; }
  /// Whether s is in G.
  bool is_goal(StateId s) const { return goal_[s] != 0; }
  /// Whether the episode ends on entering s: a goal or a terminal state.
  bool is_terminal(StateId s) const { return end_[s] != 0; }
  /// Whether some state is terminal without being a goal.
  bool has_terminal_states() const { return !terminal_.empty(); }
  std::span<const double> initial_distribution() const { return initial_; }
  double discount() const { return discount_; }
  std::size_t horizon() const { return horizon_; }

  const StateDescription& state_description(StateId s) const { return descriptions_[s]; }
  AtomId action_description(ActionId a) const { return action_descriptions_[a]; }
  const HerbrandBase& state_atoms() const { return *state_atoms_; }
  const HerbrandBase& action_atoms() const { return *action_atoms_; }
  const Vocabulary& vocabulary() const { return state_atoms_->vocabulary(); }
  /// `inRoom(r1) ∧ seeDoor(d2)`
  std::string state_name(StateId s) const;
  /// `goToDoorAppGoal(d2)`
  std::string action_name(ActionId a) const;

  /// The model as plain data, equal to what it was made from (a copy, made on each call).
  TabularRmdpData data() const;

  /// The bytes the model holds: its object, every array (by capacity, with the atoms of the state
  /// descriptions held on the heap) and both Herbrand bases (the shared vocabulary not counted).
  /// Allocator overhead is not counted.
  std::size_t memory_bytes() const;

 private:
  void compact(TabularRmdpData& data);
  void make_table();

  std::shared_ptr<const HerbrandBase> state_atoms_, action_atoms_;
  std::vector<StateDescription> descriptions_;
  std::vector<AtomId> action_descriptions_;
  std::vector<std::uint32_t> pair_offset_;     // size |S|+1
  std::vector<ActionId> pair_action_;          // A^s, increasing within a state
  std::vector<std::uint32_t> outcome_offset_;  // size (number of pairs)+1
  // T with the total reward R(s') + R(s, a, s') of each transition: what a step reads.
  std::vector<Outcome> outcomes_;
  // R(s, a, s') per outcome, kept only when it cannot be recovered exactly from an outcome's
  // total reward minus R(s') (see data()); empty otherwise.
  std::vector<double> outcome_reward_;
  bool has_transition_rewards_ = false;
  std::vector<double> state_reward_;
  std::vector<std::uint8_t> goal_;  // G as bytes
  std::vector<std::uint8_t> end_;   // goal or terminal, as bytes: tested on every environment step
  std::vector<bool> terminal_;      // as given: empty, or one flag per state
  std::vector<double> initial_;
  double discount_ = 0.95;
  std::size_t horizon_ = 500;
  // Dense (s, a) cells, when |S| x |A| is small enough and each state's pairs and a pair's outcomes
  // fit 16 bits, so that an environment step finds its row in O(1); empty otherwise (then: search
  // A^s).
  struct Cell {
    static constexpr std::uint16_t none = 0xFFFF;
    std::uint32_t first;  // first outcome of a step
    std::uint16_t count;  // outcomes of a step: 0 when a is not in A^s or s is terminal
    std::uint16_t pair;   // pair index - pair_begin(s), or none: a not in A^s
  };
  std::vector<Cell> table_;
};

/// Builds a TabularRmdp incrementally: states, actions, then transitions in any order. A^s is the
/// set of actions given a transition from s; repeated (s, a, s') entries with the same reward are
/// merged by adding their probabilities.
class TabularRmdpBuilder {
 public:
  TabularRmdpBuilder(std::shared_ptr<const HerbrandBase> state_atoms,
                     std::shared_ptr<const HerbrandBase> action_atoms);

  /// `terminal`: the episode ends on entering the state, which is not a goal.
  StateId add_state(StateDescription description, double reward = 0.0, bool goal = false,
                    bool terminal = false);
  ActionId add_action(AtomId description);
  /// T(s, a, next) += probability, with an optional R(s, a, next).
  void add_transition(StateId s, ActionId a, StateId next, double probability,
                      double transition_reward = 0.0);
  void set_initial(std::vector<double> b0) { initial_ = std::move(b0); }
  /// b0 uniform over the given states.
  void set_initial_uniform(std::span<const StateId> states);
  void set_discount(double gamma) { discount_ = gamma; }
  void set_horizon(std::size_t horizon) { horizon_ = horizon; }

  std::size_t num_states() const { return descriptions_.size(); }

  /// Assembles the CSR arrays and validates (throws ModelError).
  TabularRmdp build() const;

 private:
  struct Entry {
    StateId s;
    ActionId a;
    StateId next;
    double probability;
    double reward;
  };
  std::shared_ptr<const HerbrandBase> state_atoms_;
  std::shared_ptr<const HerbrandBase> action_atoms_;
  std::vector<StateDescription> descriptions_;
  std::vector<double> rewards_;
  std::vector<bool> goal_;
  std::vector<bool> terminal_;
  std::vector<AtomId> actions_;
  std::vector<Entry> entries_;
  std::vector<double> initial_;
  double discount_ = 0.95;
  std::size_t horizon_ = 500;
};

}  // namespace rmdp::model
