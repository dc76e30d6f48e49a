#pragma once
// The groundings of an abstract state (Section 3): its ground descriptions sigma·theta, its DNF,
// and the states of an abstraction it stands for. (Grounding an abstract *action* in a state is
// Abstraction::grounding.)

#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/state_description.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction {

/// The ground descriptions sigma·theta for every type-respecting substitution theta of sigma's
/// variables by constants of exactly their types (distinct constants for distinct variables under
/// Substitution::injective): the positive parts of the clauses of the DNF of Section 3. Sorted,
/// without duplicates. Throws AbstractionError when there are more than `limit` substitutions.
std::vector<model::StateDescription> ground_descriptions(const AbstractState& sigma,
                                                         const model::HerbrandBase& base,
                                                         Substitution substitution,
                                                         std::size_t limit = 10'000'000);

/// The DNF of Section 3 over the atoms of the `described` predicates (per PredicateId; empty = all
/// state predicates): one clause per grounding, every other described atom negated, literals
/// ordered by their arguments' names then predicate name, as in the paper's Example 1:
/// `(p1(a) ∧ ¬p2(a) ∧ ¬p3(a) ∧ ¬p1(b) ∧ ¬p2(b) ∧ ¬p3(b)) ∨ (...)`. `⊥` when there is no grounding.
std::string dnf(const AbstractState& sigma, const model::HerbrandBase& base,
                Substitution substitution, const std::vector<bool>& described = {});

/// S_sigma over the abstraction's model, from the semantics, for any conjunction sigma (not only
/// those of the abstraction): the states s whose description (the abstraction's view: atoms of
/// described predicates only; the others are not constrained) satisfies
///   variant semantics: description(s) = sigma·theta for some theta (plain or injective) --
///                      closed world: every described atom not in sigma·theta is false;
///   core semantics:    sigma·theta ⊆ description(s) for some theta, and the abstracted
///                      description maps back into sigma (theta-equivalence; the substitution
///                      kind makes no difference there, since a core embeds injectively).
/// The compiled states are exactly the states reachable from b0 that satisfy the knowledge base B,
/// so every member is a valid state; groundings that are not states are not members.
std::vector<StateId> ground_states(const Abstraction& abstraction, const AbstractState& sigma,
                                   Substitution substitution);

}  // namespace rmdp::abstraction
