#pragma once
// Internal flat form of a conjunction with variables, its canonical labelling and its core.
// Not installed: the public face is abstract_state.hpp.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"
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

/// A conjunction as flat arrays: atom i is predicate[i] applied to terms[begin[i] .. begin[i+1]).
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

Pattern to_pattern(const AbstractState& state);
AbstractState to_state(const Pattern& pattern);

/// Merges duplicate atoms and drops variables that occur nowhere (renumbering the others in order).
void normalise(Pattern& p);

/// Ranks of names: the only order canonical forms depend on (stable across the tasks of a domain
/// and across vocabularies that share names). Natural order: digit runs compare as numbers.
struct NameOrder {
  explicit NameOrder(const model::Vocabulary& vocabulary);
  std::vector<std::uint32_t> predicate_rank, constant_rank, type_rank;
};

/// Natural comparison of names (`c2` < `c10`), ties broken bytewise; a strict weak order.
bool natural_less(std::string_view a, std::string_view b);

/// Homomorphism search between two patterns: candidates are computed once by prepare(), then
/// solve() may be called with several masks over the atoms of `to`. Keeps references to both.
class HomSearch {
 public:
  void prepare(const Pattern& from, const Pattern& to, const model::Vocabulary& vocabulary);
  /// theta with from·theta ⊆ {atoms b of `to` with to_mask[b]} (mask empty = all); map[x] is a term
  /// code. `injective`: distinct variables of `from` map to distinct variables of `to`.
  /// `preset` (size from.num_vars(), or null): preset[x] != unbound fixes theta(x) to that term
  /// code in advance. `blocked` (size to.num_vars(), or null; injective only): variables of `to`
  /// that no variable of `from` may map to. Linked abstract actions use both to ask "is there an
  /// embedding of sigma that sends this variable there, and that one nowhere?".
  bool solve(const std::vector<bool>& to_mask, std::vector<std::uint32_t>& map,
             bool injective = false, const std::vector<std::uint32_t>* preset = nullptr,
             const std::vector<std::uint8_t>* blocked = nullptr);
  /// The "no term yet" code of `preset` and of map entries.
  static constexpr std::uint32_t unbound = 0xFFFFFFFFu;

 private:
  const Pattern* from_ = nullptr;
  const Pattern* to_ = nullptr;
  std::vector<std::uint32_t> all_, all_begin_, cand_, cand_begin_, order_, trail_, choice_;
  std::vector<std::size_t> marks_;
  std::vector<std::uint8_t> placed_, bound_, used_;
};

/// Canonical labelling by colour refinement and individualisation-refinement (docs/abstraction.md).
/// Holds scratch buffers: one per thread.
class Canonicalizer {
 public:
  static constexpr std::size_t max_leaves = 1'000'000;

  explicit Canonicalizer(const model::Vocabulary& vocabulary);

  /// out = the canonical form of `in`; key = its encoding (equal keys <=> variants), comparable
  /// only between patterns of this vocabulary. `normal`: `in` has no duplicate atoms and every
  /// variable occurs (skips normalise()).
  void canonicalize(const Pattern& in, Pattern& out, std::vector<std::uint32_t>& key,
                    bool normal = false);
  /// out = the core of `in` under theta-subsumption (not canonical).
  void reduce_to_core(const Pattern& in, Pattern& out);

  const NameOrder& names() const { return names_; }
  /// Leaves visited by the last canonicalize() (1 when refinement alone discretises).
  std::size_t last_leaves() const { return leaves_; }
  /// Of the last canonicalize(): variable i of the (normalised) input is variable renaming()[i] of
  /// the output. With `normal` that is the caller's numbering: one isomorphism input -> canonical
  /// form.
  const std::vector<std::uint32_t>& last_renaming() const { return renaming_; }
  /// Of the last canonicalize(): refinement alone made every colour class a singleton. Refinement
  /// is invariant under automorphisms, so then the input has no automorphism but the identity and
  /// last_renaming() is the only isomorphism onto the canonical form. (false does not imply a
  /// non-trivial automorphism: the search may still find a single best leaf.)
  bool last_rigid() const { return !branched_; }

 private:
  void initial_colours();
  void refine(std::vector<std::uint32_t>& colour);
  void search(std::vector<std::uint32_t> colour);
  void evaluate_leaf(const std::vector<std::uint32_t>& label);
  bool twins(std::uint32_t u, std::uint32_t v);
  void atom_set(const std::vector<std::uint32_t>& perm, std::vector<std::uint32_t>& out);
  std::uint32_t code(std::uint32_t term, const std::vector<std::uint32_t>& colour) const;

  const model::Vocabulary* vocabulary_;
  NameOrder names_;
  HomSearch hom_;
  Pattern p_;  // the normalised input
  std::vector<std::uint32_t> occ_begin_, occ_atom_, occ_pos_;
  std::vector<std::uint32_t> colour0_;
  std::vector<std::uint32_t> best_key_, best_label_, best_order_, key_;
  bool have_best_ = false;
  bool branched_ = false;
  std::size_t leaves_ = 0;
  std::vector<std::uint32_t> renaming_;
  std::vector<std::int8_t> twin_;  // k x k: -1 unknown, 0 no, 1 yes
  std::vector<std::uint32_t> identity_set_, scratch_set_;
  // refinement scratch
  std::vector<std::uint32_t> sig_, sig_begin_, order_, tuples_, tuple_begin_, tuple_order_,
      new_colour_, next_colour_;
};

/// Finds theta: variables of `from` -> terms of `to` (variables of the same type, or constants of
/// exactly that type; constants fixed) with from·theta ⊆ {atoms of `to` whose mask entry is
/// true}; mask empty = all atoms. map[x] is a term code.
bool find_homomorphism(const Pattern& from, const Pattern& to, const std::vector<bool>& to_mask,
                       std::vector<std::uint32_t>& map, const model::Vocabulary& vocabulary);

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
