// S_sigma from the semantics of Section 3: grounding by substitution, closed world over the
// described predicates.
//
// Section 3 defines S_sigma through the ground states satisfying B. rmdp evaluates B once, when a
// domain is compiled through the Prolog knowledge base (the compiled states are exactly the states
// reachable from b0 that satisfy B), so the groundings are looked up among the compiled states in
// C++ instead of being re-derived through Prolog here.

#include "rmdp/3_abstraction/abstraction/groundings.hpp"

#include <algorithm>
#include <numeric>

#include "grounder.hpp"
#include "membership.hpp"
#include "name_order.hpp"
#include "pattern.hpp"

namespace rmdp::abstraction {

using detail::saturated;

std::vector<model::StateDescription> ground_descriptions(const AbstractState& sigma,
                                                         const model::HerbrandBase& base,
                                                         Substitution substitution,
                                                         std::size_t limit) {
  const detail::Pattern p = detail::to_pattern(sigma);
  const auto exact = detail::exact_domains(base.vocabulary());
  detail::Grounder g(p, base, exact, substitution);
  const std::size_t n = g.count();
  if (n > limit)
    throw AbstractionError("abstract state '" + to_string(sigma, base.vocabulary()) + "' has " +
                           (n == saturated ? std::string("too many") : std::to_string(n)) +
                           " substitutions (limit " + std::to_string(limit) + ")");
  std::vector<model::StateDescription> out;
  g.enumerate([&](const std::vector<AtomId>& ids, const std::vector<std::size_t>&) {
    out.emplace_back(std::span<const AtomId>(ids));
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string dnf(const AbstractState& sigma, const model::HerbrandBase& base,
                Substitution substitution, const std::vector<bool>& described) {
  const model::Vocabulary& v = base.vocabulary();
  const auto clauses = ground_descriptions(sigma, base, substitution);
  if (clauses.empty()) return "⊥";
  // Every atom of the described predicates, ordered by argument names, then predicate name.
  std::vector<AtomId> literals;
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    if (v.predicate(p).kind != model::PredicateKind::state) continue;
    if (!described.empty() && (p >= described.size() || !described[p])) continue;
    for (std::size_t i = 0; i < base.count(p); ++i)
      literals.push_back(static_cast<AtomId>(base.offset(p) + i));
  }
  std::vector<model::Atom> atoms;
  for (const AtomId id : literals) atoms.push_back(base.atom(id));
  std::vector<std::size_t> order(literals.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& x = atoms[a].arguments;
    const auto& y = atoms[b].arguments;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
      if (x[i] != y[i]) return detail::natural_less(v.constant(x[i]).name, v.constant(y[i]).name);
    if (x.size() != y.size()) return x.size() < y.size();
    return detail::natural_less(v.predicate(atoms[a].predicate).name,
                                v.predicate(atoms[b].predicate).name);
  });
  std::string out;
  for (const model::StateDescription& clause : clauses) {
    if (!out.empty()) out += " ∨ ";
    out += "(";
    bool first = true;
    for (const std::size_t i : order) {
      if (!first) out += " ∧ ";
      first = false;
      if (!clause.contains(literals[i])) out += "¬";
      out += base.to_string(literals[i]);
    }
    out += ")";
  }
  return out;
}

std::vector<StateId> ground_states(const Abstraction& abstraction, const AbstractState& sigma,
                                   Substitution substitution) {
  const auto exact = detail::exact_domains(abstraction.vocabulary());
  detail::StateIndex index(abstraction);
  std::vector<std::uint32_t> mark(abstraction.num_states(), 0);
  return detail::ground_one(detail::to_pattern(sigma), abstraction, substitution, index, exact,
                            1'000'000, mark, 1, nullptr, nullptr);
}

}  // namespace rmdp::abstraction
