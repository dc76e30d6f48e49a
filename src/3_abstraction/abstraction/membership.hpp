#pragma once
// Which states of an abstraction a sigma stands for, by the semantics: one state matched against
// sigma, the index of the abstraction's states that the matching and the enumeration look up, and
// S_sigma of one sigma. Not installed: the public faces are groundings.hpp and verification.hpp.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "pattern.hpp"
#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction::detail {

template <class V>
using KeyMap = std::unordered_map<std::vector<std::uint32_t>, V, KeyHash>;

/// theta with sigma·theta = atoms exactly (variant semantics); theta[x] = constant.
bool match_exactly(const Pattern& sigma, const std::vector<model::Atom>& atoms,
                   const model::Vocabulary& v, Substitution substitution,
                   std::vector<ConstantId>& theta);

/// The abstraction of a ground description as a pattern, with the constant of each variable.
Pattern abstract_atoms(const std::vector<model::Atom>& atoms, const DescriptionView& view,
                       const model::Vocabulary& v, std::vector<ConstantId>& constant_of);

/// Hom-equivalence (core semantics): theta with sigma·theta ⊆ atoms, and a map back.
bool match_core(const Pattern& sigma, const std::vector<model::Atom>& atoms,
                const DescriptionView& view, const model::Vocabulary& v,
                std::vector<ConstantId>& theta);

/// The bucket key of sigma: its predicates and its atoms without variables (see StateIndex).
std::vector<std::uint32_t> sigma_bucket(const Pattern& sigma, const model::HerbrandBase& base);

/// Everything the verifier needs about the abstraction's states, built on first use.
class StateIndex {
 public:
  explicit StateIndex(const Abstraction& abs) : abs_(abs), base_(abs.model().state_atoms()) {}

  /// The states whose described atoms are exactly `ids` (sorted), or null.
  const std::vector<StateId>* by_description(const std::vector<std::uint32_t>& ids);
  /// The states whose bucket key is `key`: the predicates of the description and its atoms
  /// without abstracted constants. Every grounding of sigma (and, under core semantics, every
  /// theta-equivalent description) shares it.
  const std::vector<StateId>& bucket(const std::vector<std::uint32_t>& key);
  /// The described atoms of s, decoded.
  const std::vector<model::Atom>& atoms(StateId s);

 private:
  const Abstraction& abs_;
  const model::HerbrandBase& base_;
  KeyMap<std::vector<StateId>> descriptions_;
  KeyMap<std::vector<StateId>> buckets_;
  bool bucketed_ = false;
  std::vector<std::optional<std::vector<model::Atom>>> decoded_;
};

/// S_sigma of one sigma, by the semantics: enumeration of substitutions (variant) when there are
/// at most `max_enumerated`, else matching against the candidate states of its bucket. `mark` (one
/// entry per state) and `stamp` deduplicate the enumeration's states; `substitutions` and
/// `outside` (may be null) count the substitutions enumerated and those that are not states.
std::vector<StateId> ground_one(const Pattern& sigma, const Abstraction& abs,
                                Substitution substitution, StateIndex& index,
                                const std::vector<std::vector<ConstantId>>& exact,
                                std::size_t max_enumerated, std::vector<std::uint32_t>& mark,
                                std::uint32_t stamp, std::size_t* substitutions,
                                std::size_t* outside);

}  // namespace rmdp::abstraction::detail
