#pragma once
// Linked abstract actions: how the raw terms of a ground action's atom become alpha's terms. Not
// installed: the public face is ActionVariables::linked.
//
// The ground action's atom is abstracted with the description's numbering: an abstracted constant
// that occurs in the description is raw variable var_of[c]; one that does not gets a raw variable
// past the description's (the same constant, the same one). link_* turn those raw terms into
// alpha's terms: variable v < k of sigma (linked), k + j for the j-th distinct unlinked variable
// (fresh, named after sigma's k variables), constants unchanged.

#include <cstdint>
#include <span>
#include <vector>

#include "homomorphism.hpp"
#include "pattern.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction::detail {

/// The "not linked" entry of a link.
inline constexpr std::uint32_t unlinked = HomSearch::unbound;

/// sigma's variable of raw variable x is link[x] (unlinked: not in the description's image of
/// sigma); raw variables past link.size() are constants outside the description.
void link_by_map(std::span<const std::uint32_t> raw_args, std::span<const std::uint32_t> link,
                 std::uint32_t k, std::vector<std::uint32_t>& out);

/// Buffers of link_by_search, reused across calls (it runs once per symmetric (s, a) pair).
struct LinkScratch {
  std::vector<std::uint32_t> preset, map, link;
  std::vector<std::uint8_t> blocked, decided;
};

/// The canonical link when sigma has several embeddings into the raw description (automorphisms
/// of sigma, or several copies of a core): over all injective, type-respecting homomorphisms e of
/// sigma into the raw description, the raw action atom with e^-1 applied to the variables in e's
/// image and fresh variables elsewhere, taking the lexicographically smallest result (variables
/// compared by index, every linked variable before every fresh one). Greedy by position, which is
/// exact for a lexicographic minimum: the raw variables of the action in order of first appearance
/// each take the smallest sigma variable some embedding compatible with the earlier choices sends
/// onto them, or stay unlinked (then every compatible embedding misses them, and they are
/// blocked).
/// Returns whether it searched (false: every argument was ground or outside the description).
/// `prepared`: `search` already holds the candidates of (sigma, raw), shared by the actions of a
/// state.
bool link_by_search(const Pattern& sigma, const Pattern& raw,
                    std::span<const std::uint32_t> raw_args, const model::Vocabulary& vocabulary,
                    HomSearch& search, bool& prepared, LinkScratch& scratch,
                    std::vector<std::uint32_t>& out);

}  // namespace rmdp::abstraction::detail
