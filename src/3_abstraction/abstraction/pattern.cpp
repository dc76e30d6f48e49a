// The flat pattern form of a conjunction: conversions and normalisation.

#include "pattern.hpp"

#include <numeric>
#include <stdexcept>
#include <string>

namespace rmdp::abstraction::detail {
namespace {

constexpr std::uint32_t none = 0xFFFFFFFFu;

}  // namespace

Pattern to_pattern(const AbstractState& state) {
  Pattern p;
  p.var_type = state.variable_types;
  std::vector<std::uint32_t> args;
  for (const AbstractAtom& a : state.atoms) {
    args.clear();
    for (const Term& t : a.arguments) {
      if (t.is_variable && t.index >= state.variable_types.size())
        throw std::invalid_argument("abstract state: variable index " + std::to_string(t.index) +
                                    " but only " + std::to_string(state.variable_types.size()) +
                                    " variable types");
      args.push_back(t.is_variable ? (var_bit | t.index) : t.index);
    }
    p.add_atom(a.predicate, args);
  }
  return p;
}

AbstractState to_state(const Pattern& p) {
  AbstractState s;
  s.variable_types = p.var_type;
  s.atoms.reserve(p.num_atoms());
  for (std::size_t i = 0; i < p.num_atoms(); ++i) {
    AbstractAtom a;
    a.predicate = p.predicate[i];
    for (std::uint32_t t : p.atom(i))
      a.arguments.push_back(is_var(t) ? Term::variable(var_index(t)) : Term::constant(t));
    s.atoms.push_back(std::move(a));
  }
  return s;
}

void normalise(Pattern& p) {
  const std::size_t n = p.num_atoms();
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    if (p.predicate[a] != p.predicate[b]) return p.predicate[a] < p.predicate[b];
    return span_less(p.atom(a), p.atom(b));
  };
  std::sort(idx.begin(), idx.end(), less);
  Pattern q;
  std::vector<std::uint32_t> remap(p.num_vars(), none);
  std::vector<std::uint32_t> args;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t a = idx[j];
    if (j > 0 && p.predicate[a] == p.predicate[idx[j - 1]] &&
        span_equal(p.atom(a), p.atom(idx[j - 1])))
      continue;
    append_renamed(q, p, a, remap, none, args);
  }
  p = std::move(q);
}

}  // namespace rmdp::abstraction::detail
