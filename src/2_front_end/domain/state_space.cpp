#include "state_space.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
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

std::uint64_t StateSpace::hash(Fluents fluents) {
  std::uint64_t h = 0x243f6a8885a308d3ULL ^ fluents.size();
  for (AtomId a : fluents) {
    h = (h ^ a) * 0x9e3779b97f4a7c15ULL;
    h ^= h >> 29;
  }
  h *= 0xd6e8feb86659fd93ULL;
  return h ^ (h >> 32);
}

// Twice the slots, every state placed anew by the hash bits its slot keeps.
void StateSpace::grow_index() {
  std::vector<std::uint64_t> old = std::move(index_);
  index_.assign(old.empty() ? 1024 : 2 * old.size(), 0);
  const std::size_t mask = index_.size() - 1;
  for (const std::uint64_t slot : old) {
    if (slot == 0) continue;
    const std::size_t s = (slot & 0xffffffffULL) - 1;
    std::size_t i = hash(fluents(s)) & mask;
    while (index_[i] != 0) i = (i + 1) & mask;
    index_[i] = slot;
  }
}

std::size_t StateSpace::intern(Fluents fluents, std::uint64_t h) {
  if (2 * (size() + 1) > index_.size()) grow_index();
  const std::uint64_t tag = h & ~0xffffffffULL;
  const std::size_t mask = index_.size() - 1;
  std::size_t i = h & mask;
  for (; index_[i] != 0; i = (i + 1) & mask) {
    if ((index_[i] & ~0xffffffffULL) != tag) continue;
    const std::size_t s = (index_[i] & 0xffffffffULL) - 1;
    const Fluents known = this->fluents(s);
    if (known.size() != fluents.size()) continue;
    std::size_t k = 0;  // a loop: a call of memcmp costs more than these few atoms
    while (k < known.size() && known[k] == fluents[k]) ++k;
    if (k == known.size()) return s;
  }
  const std::size_t s = size();
  if (s >= max_states_)
    throw DomainError(
        domain_location_,
        "more than " + std::to_string(max_states_) +
            " reachable states (CompileOptions::max_states); the states found need about " +
            describe_bytes(estimated_bytes()) + " so far");
  if (s >= 0xffffffffULL) throw DomainError(domain_location_, "more than 2^32 - 1 states");
  index_[i] = tag | (s + 1);
  atoms_.insert(atoms_.end(), fluents.begin(), fluents.end());
  atom_offset_.push_back(atoms_.size());
  atom_count_ += fluents.size();
  descriptions_.emplace_back();
  rewards_.push_back(0.0);
  goals_.push_back(false);
  terminals_.push_back(false);
  edge_count_.push_back(0);
  return s;
}

void StateSpace::set_state(std::size_t s, std::span<const AtomId> description, double reward,
                           bool goal) {
  atom_count_ += description.size() - fluents(s).size();  // the derived atoms
  descriptions_[s] = model::StateDescription(description);
  rewards_[s] = reward;
  goals_[s] = goal;
}

void StateSpace::add_transition(std::size_t s, const Transition& t) {
  if (s < last_edge_state_)
    throw std::logic_error("StateSpace::add_transition: state " + std::to_string(s) +
                           " after state " + std::to_string(last_edge_state_));
  last_edge_state_ = s;
  edges_.push_back({t.action, static_cast<std::uint32_t>(t.next), t.probability, t.reward});
  ++edge_count_[s];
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
  atoms_ = {};
  atom_offset_ = {};
  index_ = {};
  descriptions_ = {};
  edges_ = {};
  edge_count_ = {};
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
  for (std::size_t s = 0; s < size(); ++s)
    if (!goals_[s] && !terminals_[s] && edge_count_[s] == 0)
      throw DomainError(d.goal ? d.goal->start : d.location,
                        "the reachable state " +
                            to_string(model::StateDescription(fluents(s)), states) +
                            " is not a goal, and no action is allowed in it (no precondition "
                            "holds there): make it a goal, declare it `terminal`, or "
                            "allow an action in it");
}

// The action atoms of the transitions, sorted: marked in a bit per atom of the action Herbrand
// base when that is not much more than the transitions (a huge base of few ground actions would
// cost more to scan than the transitions), else gathered in a hash set.
std::vector<AtomId> StateSpace::used_actions(std::size_t action_atoms) const {
  std::vector<AtomId> out;
  if (action_atoms <= std::max<std::uint64_t>(std::uint64_t{1} << 16, 64 * transition_count_)) {
    std::vector<bool> used(action_atoms, false);
    for (const Edge& t : edges_) used[t.action] = true;
    for (std::size_t a = 0; a < action_atoms; ++a)
      if (used[a]) out.push_back(static_cast<AtomId>(a));
    return out;
  }
  std::unordered_set<AtomId> used;
  for (const Edge& t : edges_) used.insert(t.action);
  out.assign(used.begin(), used.end());
  std::sort(out.begin(), out.end());
  return out;
}

// State s's pairs and outcomes, appended to d's CSR arrays: its transitions (taken from the front
// of edges_ into `row`) ordered by (action, next state) in a stable sort, equal next states of
// one action merged by adding their probabilities in the order found (as TabularRmdpBuilder
// does).
void StateSpace::add_pairs(std::size_t s, std::span<const AtomId> action_atoms, bool per_transition,
                           std::vector<Edge>& row, model::TabularRmdpData& d) {
  row.clear();
  for (std::uint32_t k = 0; k < edge_count_[s]; ++k) {
    row.push_back(edges_.front());
    edges_.pop_front();
  }
  for (Edge& e : row)
    e.action =
        static_cast<AtomId>(std::lower_bound(action_atoms.begin(), action_atoms.end(), e.action) -
                            action_atoms.begin());
  const auto before = [](const Edge& x, const Edge& y) {
    return std::tie(x.action, x.next) < std::tie(y.action, y.next);
  };
  if (row.size() <= 32) {
    // An insertion sort: stable, and without the buffer std::stable_sort allocates.
    for (std::size_t i = 1; i < row.size(); ++i) {
      const Edge e = row[i];
      std::size_t j = i;
      for (; j > 0 && before(e, row[j - 1]); --j) row[j] = row[j - 1];
      row[j] = e;
    }
  } else {
    std::stable_sort(row.begin(), row.end(), before);
  }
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
}

model::TabularRmdp StateSpace::build(const Domain& d,
                                     const std::shared_ptr<const model::HerbrandBase>& states,
                                     const std::shared_ptr<const model::HerbrandBase>& actions,
                                     CompileStatistics& statistics) {
  check_dead_ends(d, *states);
  const std::size_t n = size();
  const bool per_transition =
      std::any_of(edges_.begin(), edges_.end(), [](const Edge& t) { return t.reward != 0.0; });
  const std::vector<AtomId> action_atoms = used_actions(actions->size());
  // The search's index is no longer needed: free it before the model's arrays grow.
  atoms_ = {};
  atom_offset_ = {};
  index_ = {};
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
  std::vector<Edge> row;
  for (std::size_t s = 0; s < n; ++s) {
    add_pairs(s, action_atoms, per_transition, row, m);
    if (s % 65536 == 65535) return_free_memory();
  }
  edges_ = {};
  edge_count_ = {};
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
