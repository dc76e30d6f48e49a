#pragma once
// Homomorphisms between patterns (theta-subsumption), by backtracking. Not installed.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pattern.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction::detail {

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
  /// The order in which solve() places the atoms of `from`: most already bound variables first,
  /// then fewest candidates.
  void order_atoms(const std::vector<std::uint32_t>& map);

  const Pattern* from_ = nullptr;
  const Pattern* to_ = nullptr;
  std::vector<std::uint32_t> all_, all_begin_, cand_, cand_begin_, order_, trail_, choice_;
  std::vector<std::size_t> marks_;
  std::vector<std::uint8_t> placed_, bound_, used_;
};

/// Finds theta: variables of `from` -> terms of `to` (variables of the same type, or constants of
/// exactly that type; constants fixed) with from·theta ⊆ {atoms of `to` whose mask entry is
/// true}; mask empty = all atoms. map[x] is a term code.
bool find_homomorphism(const Pattern& from, const Pattern& to, const std::vector<bool>& to_mask,
                       std::vector<std::uint32_t>& map, const model::Vocabulary& vocabulary);

}  // namespace rmdp::abstraction::detail
