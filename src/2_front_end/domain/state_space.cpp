#include "state_space.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <utility>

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
    fluent_sets_.push_back(it->first);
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
  atom_count_ += description.size() - fluent_sets_[s].size();  // the derived atoms
  descriptions_[s] = model::StateDescription(description);
  rewards_[s] = reward;
  goals_[s] = goal;
}

void StateSpace::add_transition(std::size_t s, const Transition& t) {
  transitions_[s].push_back(t);
  ++transition_count_;
}

void StateSpace::add_initial(std::size_t s, double probability) {
  if (initial_.size() <= s) initial_.resize(s + 1, 0.0);
  initial_[s] += probability;
}

std::uint64_t StateSpace::estimated_bytes() const {
  return CompileMemoryModel::estimate(fluent_sets_.size(), atom_count_, transition_count_);
}

std::uint64_t StateSpace::estimated_bytes(std::size_t expanded) const {
  const double branching =
      expanded ? static_cast<double>(transition_count_) / static_cast<double>(expanded) : 0.0;
  const auto queued_transitions =
      static_cast<std::uint64_t>(branching * static_cast<double>(fluent_sets_.size() - expanded));
  return CompileMemoryModel::estimate(fluent_sets_.size(), atom_count_,
                                      transition_count_ + queued_transitions);
}

void StateSpace::release() {
  index_ = {};
  fluent_sets_ = {};
  queue_ = {};
  descriptions_ = {};
  transitions_ = {};
}

model::TabularRmdp StateSpace::build(const Domain& d,
                                     const std::shared_ptr<const model::HerbrandBase>& states,
                                     const std::shared_ptr<const model::HerbrandBase>& actions,
                                     CompileStatistics& statistics) const {
  // A state that is neither a goal nor terminal needs an allowed action (Section 2); the model
  // would refuse it later, naming only a state number.
  for (std::size_t s = 0; s < fluent_sets_.size(); ++s)
    if (!goals_[s] && !terminals_[s] && transitions_[s].empty())
      throw DomainError(d.goal ? d.goal->start : d.location,
                        "the reachable state " +
                            to_string(model::StateDescription(fluent_sets_[s]), *states) +
                            " is not a goal, and no action is allowed in it (no precondition "
                            "holds there): make it a goal, declare it `terminal`, or "
                            "allow an action in it");
  std::vector<AtomId> action_atoms;
  for (const auto& row : transitions_)
    for (const Transition& t : row) action_atoms.push_back(t.action);
  std::sort(action_atoms.begin(), action_atoms.end());
  action_atoms.erase(std::unique(action_atoms.begin(), action_atoms.end()), action_atoms.end());

  model::TabularRmdpBuilder builder(states, actions);
  for (std::size_t s = 0; s < fluent_sets_.size(); ++s)
    builder.add_state(descriptions_[s], rewards_[s], goals_[s], !goals_[s] && terminals_[s]);
  for (AtomId a : action_atoms) builder.add_action(a);
  for (std::size_t s = 0; s < transitions_.size(); ++s)
    for (const Transition& t : transitions_[s]) {
      const auto a = static_cast<ActionId>(
          std::lower_bound(action_atoms.begin(), action_atoms.end(), t.action) -
          action_atoms.begin());
      builder.add_transition(static_cast<StateId>(s), a, static_cast<StateId>(t.next),
                             t.probability, t.reward);
    }
  std::vector<double> initial = initial_;
  initial.resize(fluent_sets_.size(), 0.0);
  builder.set_initial(std::move(initial));
  builder.set_discount(d.discount);
  builder.set_horizon(d.horizon);
  model::TabularRmdp model = builder.build();
  statistics.states = model.num_states();
  statistics.ground_actions = model.num_actions();
  statistics.pairs = model.num_pairs();
  statistics.transitions = model.num_transitions();
  return model;
}

}  // namespace rmdp::domain
