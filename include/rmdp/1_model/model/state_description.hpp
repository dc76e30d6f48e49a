#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>

#include "rmdp/0_base/base/ids.hpp"

namespace rmdp::model {

class HerbrandBase;

/// A ground state description (Section 2): the set of its true ground atoms; every other atom of
/// the Herbrand base is false (closed world assumption, Example 1). Stored as a sorted array of
/// atom ids, inline up to ten atoms (most states never allocate: a compiled model's descriptions
/// then lie in one array, which no freed search memory fragments), so that equality, hashing and
/// membership are cheap. 48 bytes.
class StateDescription {
 public:
  static constexpr std::size_t inline_capacity = 10;

  StateDescription() = default;
  /// Sorts and removes duplicates.
  explicit StateDescription(std::span<const AtomId> atoms);
  StateDescription(std::initializer_list<AtomId> atoms)
      : StateDescription(std::span<const AtomId>(atoms.begin(), atoms.size())) {}
  StateDescription(const StateDescription& other);
  StateDescription(StateDescription&& other) noexcept;
  StateDescription& operator=(const StateDescription& other);
  StateDescription& operator=(StateDescription&& other) noexcept;
  ~StateDescription() { release(); }

  std::span<const AtomId> atoms() const { return {data(), size_}; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool contains(AtomId atom) const { return std::binary_search(data(), data() + size_, atom); }
  std::size_t hash() const;
  /// Heap bytes beyond sizeof(StateDescription): none for an inline description.
  std::size_t heap_bytes() const { return is_inline() ? 0 : size_ * sizeof(AtomId); }

  friend bool operator==(const StateDescription& a, const StateDescription& b) {
    return a.size_ == b.size_ && std::equal(a.data(), a.data() + a.size_, b.data());
  }
  friend bool operator<(const StateDescription& a, const StateDescription& b) {
    return std::lexicographical_compare(a.data(), a.data() + a.size_, b.data(), b.data() + b.size_);
  }

 private:
  bool is_inline() const { return size_ <= inline_capacity; }
  const AtomId* data() const { return is_inline() ? local_ : heap_; }
  void release() noexcept {
    if (!is_inline()) delete[] heap_;
  }
  void copy_from(const StateDescription& other);

  std::uint32_t size_ = 0;
  union {
    AtomId local_[inline_capacity] = {};  ///< when size_ <= inline_capacity
    AtomId* heap_;                        ///< otherwise: size_ atoms
  };
};

/// The conjunction in the paper's notation, `inRoom(r1) ∧ seeDoor(d2)`, atoms in id order;
/// the empty description prints as `⊤`.
std::string to_string(const StateDescription& description, const HerbrandBase& base);

}  // namespace rmdp::model

template <>
struct std::hash<rmdp::model::StateDescription> {
  std::size_t operator()(const rmdp::model::StateDescription& d) const noexcept { return d.hash(); }
};
