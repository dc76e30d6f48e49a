#pragma once
// Canonical labelling of patterns: equal canonical forms exactly for variants. Not installed: the
// public face is canonical_form() in abstract_state.hpp.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "name_order.hpp"
#include "pattern.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction::detail {

/// Canonical labelling by colour refinement and individualisation-refinement (docs/abstraction.md).
/// Holds scratch buffers: one per thread.
class Canonicalizer {
 public:
  static constexpr std::size_t max_leaves = 1'000'000;

  explicit Canonicalizer(const model::Vocabulary& vocabulary);

  /// out = the canonical form of `in`; key = its encoding (equal keys <=> variants), comparable
  /// only between patterns of this vocabulary. `normal`: `in` has no duplicate atoms and every
  /// variable occurs (skips normalise()). Throws AbstractionError past max_leaves leaves.
  void canonicalize(const Pattern& in, Pattern& out, std::vector<std::uint32_t>& key,
                    bool normal = false);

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
  void index_occurrences();
  void initial_colours();
  void refine(std::vector<std::uint32_t>& colour);
  void search(std::vector<std::uint32_t> colour);
  void evaluate_leaf(const std::vector<std::uint32_t>& label);
  bool twins(std::uint32_t u, std::uint32_t v);
  void atom_set(const std::vector<std::uint32_t>& perm, std::vector<std::uint32_t>& out);
  std::uint32_t code(std::uint32_t term, const std::vector<std::uint32_t>& colour) const;

  const model::Vocabulary* vocabulary_;
  NameOrder names_;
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

}  // namespace rmdp::abstraction::detail
