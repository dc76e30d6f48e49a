#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::model {

/// The Herbrand base HB of Section 2 restricted to one predicate kind: HB_{P_S u C} (all ground
/// state atoms) or HB_{P_A u C} (all ground actions), respecting argument types.
///
/// Atoms are numbered without being materialised: predicate p owns the id range
/// [offset(p), offset(p) + prod_i |dom(t_i)|), and an atom's id is the mixed-radix number of the
/// positions of its arguments in their types' domains. Both directions are O(arity).
/// The base snapshots the vocabulary's domains when it is built.
class HerbrandBase {
 public:
  HerbrandBase(std::shared_ptr<const Vocabulary> vocabulary, PredicateKind kind);

  const Vocabulary& vocabulary() const { return *vocabulary_; }
  const std::shared_ptr<const Vocabulary>& vocabulary_ptr() const { return vocabulary_; }
  PredicateKind kind() const { return kind_; }
  /// Number of ground atoms |HB|.
  std::size_t size() const { return size_; }

  /// Id of a well-typed ground atom; throws VocabularyError when it is ill-typed or of another
  /// kind.
  AtomId id(const Atom& atom) const;
  /// The atom with the given id; throws std::out_of_range when id >= size().
  Atom atom(AtomId id) const;
  /// The predicate of an atom id without building the atom.
  PredicateId predicate_of(AtomId id) const;
  /// Printed form of an atom id, e.g. `inRoom(r1)`.
  std::string to_string(AtomId id) const;
  /// First id of predicate p's range and the number of its ground atoms.
  AtomId offset(PredicateId p) const { return offsets_.at(p); }
  std::size_t count(PredicateId p) const { return counts_.at(p); }
  /// The bytes this base holds (its object and arrays; the vocabulary is shared, not counted).
  std::size_t memory_bytes() const;

 private:
  std::shared_ptr<const Vocabulary> vocabulary_;
  PredicateKind kind_;
  std::size_t size_ = 0;
  std::vector<AtomId> offsets_;  // per predicate; unused for predicates of the other kind
  std::vector<std::size_t> counts_;
  std::vector<PredicateId> by_offset_;            // predicates of this kind sorted by offset
  std::vector<std::vector<ConstantId>> domains_;  // snapshot of constants_of per type
};

}  // namespace rmdp::model
