#include "rmdp/1_model/model/tabular_rmdp.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::model {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

[[noreturn]] void fail(const std::string& message) {
  throw ModelError("invalid RMDP: " + message);
}

void validate(const TabularRmdpData& d);

}  // namespace

TabularRmdp::TabularRmdp(TabularRmdpData data) {
  validate(data);
  compact(data);
  make_table();
}

void TabularRmdp::compact(TabularRmdpData& d) {
  constexpr std::size_t max_index = std::numeric_limits<std::uint32_t>::max() - 1;
  if (d.pair_action.size() > max_index || d.outcome_state.size() > max_index)
    fail("more than " + std::to_string(max_index) + " pairs or outcomes");
  state_atoms_ = std::move(d.state_atoms);
  action_atoms_ = std::move(d.action_atoms);
  descriptions_ = std::move(d.state_descriptions);
  action_descriptions_ = std::move(d.action_descriptions);
  pair_offset_.assign(d.pair_offset.begin(), d.pair_offset.end());
  d.pair_offset = {};
  pair_action_ = std::move(d.pair_action);
  outcome_offset_.assign(d.outcome_offset.begin(), d.outcome_offset.end());
  d.outcome_offset = {};
  state_reward_ = std::move(d.state_reward);
  goal_.assign(d.goal.begin(), d.goal.end());
  end_ = goal_;
  for (std::size_t s = 0; s < d.terminal.size(); ++s)
    if (d.terminal[s]) end_[s] = 1;
  terminal_ = std::move(d.terminal);
  initial_ = std::move(d.initial);
  // A compiler may hand over vectors grown by push_back: their slack would stay for the model's
  // life.
  descriptions_.shrink_to_fit();
  action_descriptions_.shrink_to_fit();
  pair_action_.shrink_to_fit();
  state_reward_.shrink_to_fit();
  initial_.shrink_to_fit();
  discount_ = d.discount;
  horizon_ = d.horizon;
  has_transition_rewards_ = !d.outcome_reward.empty();
  outcomes_.reserve(d.outcome_state.size());
  bool recoverable = true;
  for (std::size_t k = 0; k < d.outcome_state.size(); ++k) {
    const StateId next = d.outcome_state[k];
    const double own = has_transition_rewards_ ? d.outcome_reward[k] : 0.0;
    const double r = state_reward_[next] + own;
    recoverable = recoverable && std::bit_cast<std::uint64_t>(r - state_reward_[next]) ==
                                     std::bit_cast<std::uint64_t>(own);
    outcomes_.push_back({next, d.outcome_probability[k], r});
  }
  d.outcome_state = {};
  d.outcome_probability = {};
  if (has_transition_rewards_ && !recoverable) {
    outcome_reward_ = std::move(d.outcome_reward);
    outcome_reward_.shrink_to_fit();
  }
}

// The dense (s, a) cells: 8 bytes each, at most 32 MiB.
void TabularRmdp::make_table() {
  constexpr std::size_t max_table = std::size_t{1} << 22;
  constexpr std::size_t max_cell = Cell::none - 1;
  const std::size_t n = num_states(), m = num_actions();
  if (n * m > max_table) return;
  for (StateId s = 0; s < n; ++s)
    if (pair_offset_[s + 1] - pair_offset_[s] > max_cell) return;
  for (std::size_t p = 0; p < num_pairs(); ++p)
    if (outcome_offset_[p + 1] - outcome_offset_[p] > max_cell) return;
  table_.assign(n * m, Cell{0, 0, Cell::none});
  for (StateId s = 0; s < n; ++s)
    for (std::uint32_t p = pair_offset_[s]; p < pair_offset_[s + 1]; ++p) {
      Cell& c = table_[s * m + pair_action_[p]];
      c.pair = static_cast<std::uint16_t>(p - pair_offset_[s]);
      if (end_[s] != 0) continue;
      c.first = outcome_offset_[p];
      c.count = static_cast<std::uint16_t>(outcome_offset_[p + 1] - outcome_offset_[p]);
    }
}

TabularRmdpData TabularRmdp::data() const {
  TabularRmdpData d;
  d.state_atoms = state_atoms_;
  d.action_atoms = action_atoms_;
  d.state_descriptions = descriptions_;
  d.action_descriptions = action_descriptions_;
  d.pair_offset.assign(pair_offset_.begin(), pair_offset_.end());
  d.pair_action = pair_action_;
  d.outcome_offset.assign(outcome_offset_.begin(), outcome_offset_.end());
  d.outcome_state.reserve(outcomes_.size());
  d.outcome_probability.reserve(outcomes_.size());
  for (const Outcome& o : outcomes_) {
    d.outcome_state.push_back(o.state);
    d.outcome_probability.push_back(o.probability);
  }
  if (!outcome_reward_.empty()) {
    d.outcome_reward = outcome_reward_;
  } else if (has_transition_rewards_) {
    d.outcome_reward.reserve(outcomes_.size());
    for (const Outcome& o : outcomes_)
      d.outcome_reward.push_back(o.reward - state_reward_[o.state]);
  }
  d.state_reward = state_reward_;
  d.goal.assign(goal_.begin(), goal_.end());
  d.terminal = terminal_;
  d.initial = initial_;
  d.discount = discount_;
  d.horizon = horizon_;
  return d;
}

namespace {

template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  if constexpr (std::is_same_v<T, bool>)
    return (v.capacity() + 7) / 8;
  else
    return v.capacity() * sizeof(T);
}

}  // namespace

std::size_t TabularRmdp::memory_bytes() const {
  std::size_t n = sizeof(*this) + bytes_of(descriptions_) + bytes_of(action_descriptions_) +
                  bytes_of(pair_offset_) + bytes_of(pair_action_) + bytes_of(outcome_offset_) +
                  bytes_of(outcomes_) + bytes_of(outcome_reward_) + bytes_of(state_reward_) +
                  bytes_of(goal_) + bytes_of(end_) + bytes_of(terminal_) + bytes_of(initial_) +
                  bytes_of(table_);
  for (const StateDescription& d : descriptions_) n += d.heap_bytes();
  if (state_atoms_) n += state_atoms_->memory_bytes();
  if (action_atoms_) n += action_atoms_->memory_bytes();
  return n;
}

std::string TabularRmdp::state_name(StateId s) const {
  return to_string(descriptions_.at(s), *state_atoms_);
}

std::string TabularRmdp::action_name(ActionId a) const {
  return action_atoms_->to_string(action_descriptions_.at(a));
}

namespace {

// The Herbrand bases, the array sizes and offsets, gamma and H.
void validate_shape(const TabularRmdpData& d) {
  if (!d.state_atoms || !d.action_atoms) fail("the state and action Herbrand bases are required");
  if (d.state_atoms->kind() != PredicateKind::state ||
      d.action_atoms->kind() != PredicateKind::action)
    fail("state_atoms must be HB over P_S and action_atoms HB over P_A");
  if (d.state_atoms->vocabulary_ptr() != d.action_atoms->vocabulary_ptr())
    fail("the state and action Herbrand bases must share one vocabulary");
  const std::size_t n = d.state_descriptions.size();
  if (n == 0) fail("the state space is empty");
  auto require_size = [](const char* what, std::size_t got, std::size_t want) {
    if (got != want)
      fail(std::string(what) + " has " + std::to_string(got) + " entries, expected " +
           std::to_string(want));
  };
  require_size("state_reward", d.state_reward.size(), n);
  require_size("goal", d.goal.size(), n);
  if (!d.terminal.empty()) require_size("terminal", d.terminal.size(), n);
  require_size("initial (b0)", d.initial.size(), n);
  require_size("pair_offset", d.pair_offset.size(), n + 1);
  if (d.pair_offset.front() != 0 || d.pair_offset.back() != d.pair_action.size())
    fail("pair_offset must start at 0 and end at the number of pairs");
  const std::size_t pairs = d.pair_action.size();
  require_size("outcome_offset", d.outcome_offset.size(), pairs + 1);
  if (d.outcome_offset.front() != 0 || d.outcome_offset.back() != d.outcome_state.size())
    fail("outcome_offset must start at 0 and end at the number of outcomes");
  require_size("outcome_probability", d.outcome_probability.size(), d.outcome_state.size());
  if (!d.outcome_reward.empty())
    require_size("outcome_reward", d.outcome_reward.size(), d.outcome_state.size());
  if (!(d.discount >= 0.0 && d.discount < 1.0))
    fail("discount gamma = " + number(d.discount) + " is not in [0, 1)");
  if (d.horizon == 0) fail("horizon H must be at least 1");
}

// The first state whose description an earlier state has too, with the first state of that
// description; n when the descriptions are distinct. The states go into an open-addressing table
// of state numbers in order (at most 8 bytes a state, no copy of a description), so the first
// one that finds its description there is the first that repeats one.
std::pair<StateId, StateId> first_repeated(const std::vector<StateDescription>& descriptions) {
  const auto n = static_cast<StateId>(descriptions.size());
  std::size_t slots = 16;
  while (slots < 2 * static_cast<std::size_t>(n)) slots *= 2;
  const std::size_t mask = slots - 1;
  std::vector<StateId> table(slots, 0);  // state + 1; 0 for an empty slot
  for (StateId s = 0; s < n; ++s) {
    std::size_t h = descriptions[s].hash();
    h ^= h >> 29;  // FNV-1a's low bits alone index the table poorly
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      if (table[i] == 0) {
        table[i] = s + 1;
        break;
      }
      if (descriptions[table[i] - 1] == descriptions[s]) return {table[i] - 1, s};
    }
  }
  return {n, n};
}

// Descriptions: atoms in range, states pairwise distinct, finite rewards, distinct actions.
void validate_descriptions(const TabularRmdpData& d) {
  const std::size_t n = d.state_descriptions.size();
  const auto [earlier, repeated] = first_repeated(d.state_descriptions);
  for (StateId s = 0; s < n; ++s) {
    for (AtomId a : d.state_descriptions[s].atoms())
      if (a >= d.state_atoms->size())
        fail("state " + std::to_string(s) + " holds atom id " + std::to_string(a) + " outside HB");
    if (s == repeated)
      fail("states " + std::to_string(earlier) + " and " + std::to_string(s) +
           " have the same description " + to_string(d.state_descriptions[s], *d.state_atoms));
    if (!std::isfinite(d.state_reward[s]))
      fail("state " + std::to_string(s) + ": R(s) is not finite");
  }
  std::vector<AtomId> sorted_actions(d.action_descriptions);
  std::sort(sorted_actions.begin(), sorted_actions.end());
  if (std::adjacent_find(sorted_actions.begin(), sorted_actions.end()) != sorted_actions.end())
    fail("two ground actions share one description");
  for (AtomId a : d.action_descriptions)
    if (a >= d.action_atoms->size()) fail("action atom id " + std::to_string(a) + " outside HB_A");
}

// A^s, T and R(s, a, s') of every state, and absorbing goals. The labels that name a state and
// an action are made only for the check that fails: formatting them for every pair cost more
// than the checks.
void validate_transitions(const TabularRmdpData& d) {
  const std::size_t n = d.state_descriptions.size();
  auto state_label = [&](StateId s) {
    return "state " + std::to_string(s) + " (" +
           to_string(d.state_descriptions[s], *d.state_atoms) + ")";
  };
  auto action_label = [&](ActionId a) {
    return "action " + std::to_string(a) + " (" +
           d.action_atoms->to_string(d.action_descriptions[a]) + ")";
  };

  for (StateId s = 0; s < n; ++s) {
    if (d.pair_offset[s] > d.pair_offset[s + 1]) fail("pair_offset decreases at " + state_label(s));
    const bool terminal = !d.terminal.empty() && d.terminal[s];
    if (!d.goal[s] && !terminal && d.pair_offset[s] == d.pair_offset[s + 1])
      fail(state_label(s) + " is not a goal state and has no allowed action");
    for (std::size_t p = d.pair_offset[s]; p < d.pair_offset[s + 1]; ++p) {
      const ActionId a = d.pair_action[p];
      if (a >= d.action_descriptions.size())
        fail(state_label(s) + " allows action id " + std::to_string(a) + ", but there are only " +
             std::to_string(d.action_descriptions.size()) + " actions");
      if (p > d.pair_offset[s] && d.pair_action[p - 1] >= a)
        fail(state_label(s) + ": allowed actions must be strictly increasing");
      const auto fail_at = [&](const std::string& what) {
        fail(state_label(s) + ", " + action_label(a) + what);
      };
      const std::size_t begin = d.outcome_offset[p], end = d.outcome_offset[p + 1];
      if (begin >= end) fail_at(" has no outcome");
      double sum = 0.0;
      for (std::size_t k = begin; k < end; ++k) {
        const double prob = d.outcome_probability[k];
        const StateId next = d.outcome_state[k];
        if (next >= n)
          fail_at(" leads to state id " + std::to_string(next) + " (only " + std::to_string(n) +
                  " states)");
        if (k > begin && d.outcome_state[k - 1] >= next)
          fail_at(": outcomes must list distinct next states in increasing order");
        if (!(prob >= 0.0 && prob <= 1.0))
          fail_at(": T(s, a, s') = " + number(prob) + " for next state " + std::to_string(next) +
                  " is not in [0, 1]");
        if (!d.outcome_reward.empty() && !std::isfinite(d.outcome_reward[k]))
          fail_at(": R(s, a, s') is not finite");
        sum += prob;
      }
      if (std::abs(sum - 1.0) > TabularRmdp::probability_tolerance)
        fail_at(": outcome probabilities sum to " + number(sum) + ", expected 1 (tolerance 1e-9)");
      if ((d.goal[s] || terminal) && (end - begin != 1 || d.outcome_state[begin] != s))
        fail_at(std::string(": a ") + (d.goal[s] ? "goal" : "terminal") +
                " state must be absorbing (T(s, a, s) = 1), but it leads to state " +
                std::to_string(d.outcome_state[begin] == s && end - begin > 1
                                   ? d.outcome_state[begin + 1]
                                   : d.outcome_state[begin]));
    }
  }
}

// b0 is a distribution.
void validate_initial(const TabularRmdpData& d) {
  const std::size_t n = d.state_descriptions.size();
  double total = 0.0;
  for (StateId s = 0; s < n; ++s) {
    const double b = d.initial[s];
    if (!(b >= 0.0 && b <= 1.0))
      fail("b0(" + std::to_string(s) + ") = " + number(b) + " is not in [0, 1]");
    total += b;
  }
  if (std::abs(total - 1.0) > TabularRmdp::probability_tolerance)
    fail("b0 sums to " + number(total) + ", expected 1 (tolerance 1e-9)");
}

}  // namespace

namespace {

void validate(const TabularRmdpData& d) {
  validate_shape(d);
  validate_descriptions(d);
  validate_transitions(d);
  validate_initial(d);
}

}  // namespace

TabularRmdpBuilder::TabularRmdpBuilder(std::shared_ptr<const HerbrandBase> state_atoms,
                                       std::shared_ptr<const HerbrandBase> action_atoms)
    : state_atoms_(std::move(state_atoms)), action_atoms_(std::move(action_atoms)) {}

StateId TabularRmdpBuilder::add_state(StateDescription description, double reward, bool goal,
                                      bool terminal) {
  const auto id = static_cast<StateId>(descriptions_.size());
  descriptions_.push_back(std::move(description));
  rewards_.push_back(reward);
  goal_.push_back(goal);
  terminal_.push_back(terminal);
  return id;
}

ActionId TabularRmdpBuilder::add_action(AtomId description) {
  const auto id = static_cast<ActionId>(actions_.size());
  actions_.push_back(description);
  return id;
}

void TabularRmdpBuilder::add_transition(StateId s, ActionId a, StateId next, double probability,
                                        double transition_reward) {
  entries_.push_back({s, a, next, probability, transition_reward});
}

void TabularRmdpBuilder::set_initial_uniform(std::span<const StateId> states) {
  initial_.assign(descriptions_.size(), 0.0);
  if (states.empty()) return;
  const double p = 1.0 / static_cast<double>(states.size());
  for (StateId s : states) {
    if (s >= initial_.size()) throw ModelError("b0: unknown state id " + std::to_string(s));
    initial_[s] += p;
  }
}

void append_outcome(TabularRmdpData& d, std::size_t row_begin, StateId s, ActionId a, StateId next,
                    double probability, double reward, bool per_transition) {
  if (d.outcome_state.size() > row_begin && d.outcome_state.back() == next) {
    if (per_transition && d.outcome_reward.back() != reward)
      throw ModelError("invalid RMDP: state " + std::to_string(s) + ", action " +
                       std::to_string(a) + " reaches state " + std::to_string(next) +
                       " with two different rewards");
    d.outcome_probability.back() += probability;
    return;
  }
  d.outcome_state.push_back(next);
  d.outcome_probability.push_back(probability);
  if (per_transition) d.outcome_reward.push_back(reward);
}

TabularRmdp TabularRmdpBuilder::build() const {
  const std::size_t n = descriptions_.size();
  for (const Entry& e : entries_)
    if (e.s >= n || e.next >= n || e.a >= actions_.size())
      throw ModelError("invalid RMDP: transition (" + std::to_string(e.s) + ", " +
                       std::to_string(e.a) + ", " + std::to_string(e.next) +
                       ") names an unknown state or action");
  std::vector<Entry> entries(entries_);
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.s, x.a, x.next) < std::tie(y.s, y.a, y.next);
  });
  const bool per_transition =
      std::any_of(entries.begin(), entries.end(), [](const Entry& e) { return e.reward != 0.0; });

  TabularRmdpData d;
  d.state_atoms = state_atoms_;
  d.action_atoms = action_atoms_;
  d.state_descriptions = descriptions_;
  d.action_descriptions = actions_;
  d.state_reward = rewards_;
  d.goal = goal_;
  // Empty without terminal states: such a model is as before they existed.
  if (std::find(terminal_.begin(), terminal_.end(), true) != terminal_.end())
    d.terminal = terminal_;
  d.initial = initial_;
  d.discount = discount_;
  d.horizon = horizon_;
  d.pair_offset.assign(n + 1, 0);
  d.outcome_offset.push_back(0);
  for (std::size_t i = 0; i < entries.size();) {
    const Entry& first = entries[i];
    d.pair_action.push_back(first.a);
    ++d.pair_offset[first.s + 1];
    // One pair: merge equal next states that pay the same reward.
    for (; i < entries.size() && entries[i].s == first.s && entries[i].a == first.a; ++i) {
      const Entry& e = entries[i];
      append_outcome(d, d.outcome_offset.back(), e.s, e.a, e.next, e.probability, e.reward,
                     per_transition);
    }
    d.outcome_offset.push_back(d.outcome_state.size());
  }
  for (std::size_t s = 0; s < n; ++s) d.pair_offset[s + 1] += d.pair_offset[s];
  return TabularRmdp(std::move(d));
}

}  // namespace rmdp::model
