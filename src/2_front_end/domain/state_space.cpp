#include "state_space.hpp"

#include <algorithm>
#include <sstream>
#include <tuple>
#include <unordered_set>
#include <utility>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rmdp::domain {

std::string describe_bytes(std::uint64_t n) {
  std::ostringstream out;
  out.precision(n >= (std::uint64_t{10} << 30) ? 0 : 1);
  if (n >= (std::uint64_t{1} << 30))
    out << std::fixed << static_cast<double>(n) / static_cast<double>(std::uint64_t{1} << 30)
        << " GiB";
  else if (n >= (std::uint64_t{1} << 20))
    out << std::fixed << static_cast<double>(n) / static_cast<double>(std::uint64_t{1} << 20)
        << " MiB";
  else
    out << n << " bytes";
  return out.str();
}

std::size_t StateSpace::intern(FluentSet fluents) {
  auto [it, fresh] = index_.emplace(std::move(fluents), fluent_sets_.size());
  if (fresh) {
    if (fluent_sets_.size() >= max_states_) {
      index_.erase(it);
      throw DomainError(
          domain_location_,
          "more than " + std::to_string(max_states_) +
              " reachable states (CompileOptions::max_states); the states found need about " +
              describe_bytes(estimated_bytes()) + " so far");
    }
    atom_count_ += it->first.size();
    fluent_sets_.push_back(&it->first);
    queue_.push_back(it->second);
    descriptions_.emplace_back();
    rewards_.push_back(0.0);
    goals_.push_back(false);
    terminals_.push_back(false);
    transitions_.emplace_back();
  }
  return it->second;
}

std::size_t StateSpace::next_queued() {
  const std::size_t s = queue_.front();
  queue_.pop_front();
  return s;
}

void StateSpace::set_state(std::size_t s, std::vector<AtomId> description, double reward,
                           bool goal) {
  atom_count_ += description.size() - fluent_sets_[s]->size();  // the derived atoms
  descriptions_[s] = model::StateDescription(description);
  rewards_[s] = reward;
  goals_[s] = goal;
}

void StateSpace::add_transition(std::size_t s, const Transition& t) {
  transitions_[s].push_back(
      {t.action, static_cast<std::uint32_t>(t.next), t.probability, t.reward});
  ++transition_count_;
}

void StateSpace::add_initial(std::size_t s, double probability) {
  if (initial_.size() <= s) initial_.resize(s + 1, 0.0);
  initial_[s] += probability;
}

std::uint64_t StateSpace::estimated_bytes() const {
  return CompileMemoryModel::estimate(size(), atom_count_, transition_count_);
}

std::uint64_t StateSpace::estimated_bytes(std::size_t expanded) const {
  const double branching =
      expanded ? static_cast<double>(transition_count_) / static_cast<double>(expanded) : 0.0;
  const auto queued_transitions =
      static_cast<std::uint64_t>(branching * static_cast<double>(size() - expanded));
  return CompileMemoryModel::estimate(size(), atom_count_, transition_count_ + queued_transitions);
}

void StateSpace::release() {
  fluent_sets_ = {};
  index_ = {};
  queue_ = {};
  descriptions_ = {};
  transitions_ = {};
}

namespace {

// The search's small blocks, once freed, stay resident in the allocator's free lists; glibc can
// hand their pages back, so that the model's arrays do not come on top of them.
void return_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace

void StateSpace::check_dead_ends(const Domain& d, const model::HerbrandBase& states) const {
  // A state that is neither a goal nor terminal needs an allowed action (Section 2); the model
  // would refuse it later, naming only a state number.
  for (std::size_t s = 0; s < fluent_sets_.size(); ++s)
    if (!goals_[s] && !terminals_[s] && transitions_[s].empty())
      throw DomainError(d.goal ? d.goal->start : d.location,
                        "the reachable state " +
                            to_string(model::StateDescription(*fluent_sets_[s]), states) +
                            " is not a goal, and no action is allowed in it (no precondition "
                            "holds there): make it a goal, declare it `terminal`, or "
                            "allow an action in it");
}

// State s's pairs and outcomes, appended to d's CSR arrays: its transitions ordered by (action,
// next state) in a stable sort, equal next states of one action merged by adding their
// probabilities in the order found (as TabularRmdpBuilder does).
void StateSpace::add_pairs(std::size_t s, std::span<const AtomId> action_atoms, bool per_transition,
                           model::TabularRmdpData& d) {
  std::vector<Edge>& row = transitions_[s];
  for (Edge& e : row)
    e.action =
        static_cast<AtomId>(std::lower_bound(action_atoms.begin(), action_atoms.end(), e.action) -
                            action_atoms.begin());
  std::stable_sort(row.begin(), row.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.action, x.next) < std::tie(y.action, y.next);
  });
  for (std::size_t i = 0; i < row.size();) {
    const ActionId a = row[i].action;
    d.pair_action.push_back(a);
    const std::size_t row_begin = d.outcome_state.size();
    for (; i < row.size() && row[i].action == a; ++i) {
      const Edge& e = row[i];
      model::append_outcome(d, row_begin, static_cast<StateId>(s), a, e.next, e.probability,
                            e.reward, per_transition);
    }
    d.outcome_offset.push_back(d.outcome_state.size());
  }
  d.pair_offset.push_back(d.pair_action.size());
  row = {};
}

model::TabularRmdp StateSpace::build(const Domain& d,
                                     const std::shared_ptr<const model::HerbrandBase>& states,
                                     const std::shared_ptr<const model::HerbrandBase>& actions,
                                     CompileStatistics& statistics) {
  check_dead_ends(d, *states);
  const std::size_t n = fluent_sets_.size();
  std::unordered_set<AtomId> used;
  bool per_transition = false;
  for (const auto& row : transitions_)
    for (const Edge& t : row) {
      used.insert(t.action);
      per_transition = per_transition || t.reward != 0.0;
    }
  std::vector<AtomId> action_atoms(used.begin(), used.end());
  std::sort(action_atoms.begin(), action_atoms.end());
  // The search's index is no longer needed: free it before the model's arrays grow.
  fluent_sets_ = {};
  index_ = {};
  queue_ = {};
  return_free_memory();

  model::TabularRmdpData m;
  m.state_atoms = states;
  m.action_atoms = actions;
  m.state_descriptions = std::move(descriptions_);
  m.action_descriptions = action_atoms;
  m.pair_offset.reserve(n + 1);
  m.pair_offset.push_back(0);
  m.outcome_offset.push_back(0);
  m.outcome_state.reserve(transition_count_);
  m.outcome_probability.reserve(transition_count_);
  if (per_transition) m.outcome_reward.reserve(transition_count_);
  for (std::size_t s = 0; s < n; ++s) {
    add_pairs(s, action_atoms, per_transition, m);
    if (s % 65536 == 65535) return_free_memory();
  }
  transitions_ = {};
  return_free_memory();
  m.state_reward = std::move(rewards_);
  m.goal = goals_;
  // Empty without terminal states that are not goals: such a model is as before they existed.
  for (std::size_t s = 0; s < n; ++s)
    if (terminals_[s] && !goals_[s]) {
      m.terminal.assign(n, false);
      for (std::size_t t = 0; t < n; ++t) m.terminal[t] = terminals_[t] && !goals_[t];
      break;
    }
  m.initial = std::move(initial_);
  m.initial.resize(n, 0.0);
  m.discount = d.discount;
  m.horizon = d.horizon;
  model::TabularRmdp model(std::move(m));
  statistics.states = model.num_states();
  statistics.ground_actions = model.num_actions();
  statistics.pairs = model.num_pairs();
  statistics.transitions = model.num_transitions();
  return model;
}

}  // namespace rmdp::domain
