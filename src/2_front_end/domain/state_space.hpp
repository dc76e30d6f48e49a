#pragma once
// The states a compilation's breadth-first search has found, their transitions and b0, with the
// memory they take by CompileMemoryModel; and the TabularRmdp made from them at the end.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// Fluent sets are the identity of a state: sorted atom ids.
using FluentSet = std::vector<AtomId>;
/// A fluent set held elsewhere (by the state space, a batch, an expansion).
using Fluents = std::span<const AtomId>;

struct Transition {
  AtomId action;  ///< in the action Herbrand base
  std::size_t next;
  double probability;
  double reward;
};

/// "512 bytes", "3.5 MiB", "1.2 GiB", "12 GiB".
std::string describe_bytes(std::uint64_t n);

class StateSpace {
 public:
  /// Errors name `domain_location` (the domain's declaration).
  StateSpace(std::size_t max_states, SourceLocation domain_location)
      : max_states_(max_states), domain_location_(std::move(domain_location)) {}

  /// The state of `fluents` (sorted, distinct), queued for expansion when it is new. Throws
  /// DomainError beyond max_states, with the memory the states found need.
  std::size_t intern(Fluents fluents) { return intern(fluents, hash(fluents)); }
  /// The same with the set's hash(), as made where the set was.
  std::size_t intern(Fluents fluents, std::uint64_t hash);
  /// The hash of a fluent set that the state space's index uses.
  static std::uint64_t hash(Fluents fluents);
  /// A hint: the fluent set of this hash will be interned soon.
  void prefetch(std::uint64_t hash) const {
    if (!index_.empty()) __builtin_prefetch(&index_[hash & (index_.size() - 1)]);
  }
  /// The queue is the states in the order found: those not yet handed out by next_queued.
  bool has_queued() const { return next_queued_ < size(); }
  std::size_t next_queued() { return next_queued_++; }

  std::size_t size() const { return goals_.size(); }
  /// Valid until the next intern of a new state.
  Fluents fluents(std::size_t s) const {
    return {atoms_.data() + atom_offset_[s], atom_offset_[s + 1] - atom_offset_[s]};
  }
  bool is_goal(std::size_t s) const { return goals_[s]; }
  /// Whether a terminal condition holds in state s (set while it is expanded).
  bool is_terminal(std::size_t s) const { return terminals_[s]; }
  void set_terminal(std::size_t s) { terminals_[s] = true; }
  std::uint64_t transitions() const { return transition_count_; }

  /// What the state query says of state s: its description (fluents and derived atoms, sorted),
  /// R(s) and whether it is a goal.
  void set_state(std::size_t s, std::span<const AtomId> description, double reward, bool goal);
  /// The transitions of a state are added after those of every state with a lower number (as
  /// the search expands them), else std::logic_error.
  void add_transition(std::size_t s, const Transition& t);
  void add_initial(std::size_t s, double probability);

  /// The memory of the states, atoms and transitions found so far.
  std::uint64_t estimated_bytes() const;
  /// The memory of the search once every state found is expanded: the queued states will add
  /// transitions at the average branching of the `expanded` ones.
  std::uint64_t estimated_bytes(std::size_t expanded) const;

  /// Frees the search's memory (after std::bad_alloc: the message needs some).
  void release();

  /// The model of the states found, their ground actions numbered by atom id (independent of the
  /// search order). Throws DomainError for a reachable state that is neither a goal nor has an
  /// allowed action. Fills `statistics` but for constraint_checks and seconds. Consumes the
  /// search (afterwards only size() and transitions() keep their meaning): each state's
  /// transitions are freed as soon as the model's arrays hold them, so that the search and the
  /// model are never both whole in memory.
  model::TabularRmdp build(const Domain& domain,
                           const std::shared_ptr<const model::HerbrandBase>& states,
                           const std::shared_ptr<const model::HerbrandBase>& actions,
                           CompileStatistics& statistics);

 private:
  // A transition as held during the search: 24 bytes.
  struct Edge {
    AtomId action;
    std::uint32_t next;
    double probability;
    double reward;
  };
  void check_dead_ends(const Domain& domain, const model::HerbrandBase& states) const;
  std::vector<AtomId> used_actions(std::size_t action_atoms) const;
  void add_pairs(std::size_t s, std::span<const AtomId> action_atoms, bool per_transition,
                 std::vector<Edge>& row, model::TabularRmdpData& d);
  void grow_index();

  std::size_t max_states_;
  SourceLocation domain_location_;
  // The fluent sets of the states, one after another: state s holds
  // atoms_[atom_offset_[s], atom_offset_[s + 1]).
  std::vector<AtomId> atoms_;
  std::vector<std::size_t> atom_offset_{0};
  // Open addressing with linear probing, at most half full: per slot, the upper 32 bits of the
  // fluent set's hash and its state number + 1 (0: an empty slot). No allocation per state, and
  // a mismatch is mostly told by the hash bits without reading the atoms.
  std::vector<std::uint64_t> index_;
  std::size_t next_queued_ = 0;
  std::vector<model::StateDescription> descriptions_;
  std::vector<double> rewards_;
  std::vector<bool> goals_;
  std::vector<bool> terminals_;
  // The transitions in the order of their states (the order they are added): state s has
  // edge_count_[s] of them. A deque grows without moving them and is consumed from its front
  // when the model is built, freeing its blocks as it goes.
  std::deque<Edge> edges_;
  std::vector<std::uint32_t> edge_count_;
  std::size_t last_edge_state_ = 0;
  std::vector<double> initial_;
  std::uint64_t atom_count_ = 0, transition_count_ = 0;
};

}  // namespace rmdp::domain
