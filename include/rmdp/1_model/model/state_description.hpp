#pragma once

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>

#include <boost/container/small_vector.hpp>

#include "rmdp/0_base/base/ids.hpp"

namespace rmdp::model {

class HerbrandBase;

/// A ground state description (Section 2): the set of its true ground atoms; every other atom of
/// the Herbrand base is false (closed world assumption, Example 1). Stored as a sorted small vector
/// of atom ids, so that equality, hashing and membership are cheap and most states never allocate.
class StateDescription {
 public:
  using Storage = boost::container::small_vector<AtomId, 6>;

  StateDescription() = default;
  /// Sorts and removes duplicates.
  explicit StateDescription(std::span<const AtomId> atoms);
  StateDescription(std::initializer_list<AtomId> atoms)
      : StateDescription(std::span<const AtomId>(atoms.begin(), atoms.size())) {}

  std::span<const AtomId> atoms() const { return {atoms_.data(), atoms_.size()}; }
  std::size_t size() const { return atoms_.size(); }
  bool empty() const { return atoms_.empty(); }
  bool contains(AtomId atom) const {
    return std::binary_search(atoms_.begin(), atoms_.end(), atom);
  }
  std::size_t hash() const;

  friend bool operator==(const StateDescription& a, const StateDescription& b) {
    return a.atoms_ == b.atoms_;
  }
  friend bool operator<(const StateDescription& a, const StateDescription& b) {
    return a.atoms_ < b.atoms_;
  }

 private:
  Storage atoms_;
};

/// The conjunction in the paper's notation, `inRoom(r1) ∧ seeDoor(d2)`, atoms in id order;
/// the empty description prints as `⊤`.
std::string to_string(const StateDescription& description, const HerbrandBase& base);

}  // namespace rmdp::model

template <>
struct std::hash<rmdp::model::StateDescription> {
  std::size_t operator()(const rmdp::model::StateDescription& d) const noexcept { return d.hash(); }
};
