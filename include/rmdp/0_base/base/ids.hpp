#pragma once
// Dense integer ids for everything the relational vocabulary interns. Plain aliases rather than
// strong types: they index flat arrays in the learners' inner loops.

#include <cstdint>

namespace rmdp {

using TypeId = std::uint32_t;
using ConstantId = std::uint32_t;
using PredicateId = std::uint32_t;
/// Index of a ground atom in a Herbrand base (see HerbrandBase).
using AtomId = std::uint32_t;
/// Index of a ground state of a compiled RMDP, 0..|S|-1.
using StateId = std::uint32_t;
/// Index of a ground action of a compiled RMDP, 0..|A|-1.
using ActionId = std::uint32_t;

}  // namespace rmdp
