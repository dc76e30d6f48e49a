#pragma once
// Internal flat form of a conjunction with variables, and its conversions to and from the public
// AbstractState. Not installed: the public face is abstract_state.hpp.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"

namespace rmdp::abstraction::detail {

/// A term code: var_bit | variable index, or a ConstantId.
inline constexpr std::uint32_t var_bit = 0x80000000u;
inline bool is_var(std::uint32_t code) {
  return (code & var_bit) != 0;
}
inline std::uint32_t var_index(std::uint32_t code) {
  return code & ~var_bit;
}

/// Hash of a canonical key (FNV-1a with a final mix per word).
struct KeyHash {
  std::size_t operator()(const std::vector<std::uint32_t>& key) const noexcept {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::uint32_t x : key) {
      h ^= x;
      h *= 0x100000001b3ULL;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

/// A conjunction as flat arrays: atom i is predicate[i] applied to terms[begin[i] .. begin[i+1]).
struct Pattern {
  std::vector<PredicateId> predicate;
  std::vector<std::uint32_t> begin{0};
  std::vector<std::uint32_t> terms;
  std::vector<TypeId> var_type;

  std::size_t num_atoms() const { return predicate.size(); }
  std::size_t num_vars() const { return var_type.size(); }
  std::span<const std::uint32_t> atom(std::size_t i) const {
    return {terms.data() + begin[i], begin[i + 1] - begin[i]};
  }
  void clear() {
    predicate.clear();
    begin.assign(1, 0);
    terms.clear();
    var_type.clear();
  }
  void add_atom(PredicateId p, std::span<const std::uint32_t> args) {
    predicate.push_back(p);
    terms.insert(terms.end(), args.begin(), args.end());
    begin.push_back(static_cast<std::uint32_t>(terms.size()));
  }
};

/// Throws std::invalid_argument when a variable index has no type.
Pattern to_pattern(const AbstractState& state);
AbstractState to_state(const Pattern& pattern);

/// Merges duplicate atoms and drops variables that occur nowhere (renumbering the others in order).
void normalise(Pattern& p);

inline bool span_less(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}
inline bool span_equal(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

/// Appends atom `atom` of `from` to `to`, renaming its variables in order of first appearance:
/// `rename[v]` is v's new index (`unset` until seen; then a variable of `to` with v's type).
inline void append_renamed(Pattern& to, const Pattern& from, std::uint32_t atom,
                           std::vector<std::uint32_t>& rename, std::uint32_t unset,
                           std::vector<std::uint32_t>& scratch) {
  scratch.clear();
  for (std::uint32_t t : from.atom(atom)) {
    if (!is_var(t)) {
      scratch.push_back(t);
      continue;
    }
    std::uint32_t& r = rename[var_index(t)];
    if (r == unset) {
      r = static_cast<std::uint32_t>(to.var_type.size());
      to.var_type.push_back(from.var_type[var_index(t)]);
    }
    scratch.push_back(var_bit | r);
  }
  to.add_atom(from.predicate[atom], scratch);
}

}  // namespace rmdp::abstraction::detail
