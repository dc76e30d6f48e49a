#include "rmdp/1_model/model/state_description.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "rmdp/1_model/model/herbrand_base.hpp"

namespace rmdp::model {

StateDescription::StateDescription(std::span<const AtomId> atoms) {
  const std::size_t given = atoms.size();
  if (given > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("a state description of more than 2^32 - 1 atoms");
  AtomId* out = given <= inline_capacity ? local_ : new AtomId[given];
  std::copy(atoms.begin(), atoms.end(), out);
  std::sort(out, out + given);
  const auto kept = static_cast<std::size_t>(std::unique(out, out + given) - out);
  if (given > inline_capacity) {
    if (kept <= inline_capacity) {
      std::copy(out, out + kept, local_);  // duplicates removed: back to inline storage
      delete[] out;
    } else {
      heap_ = out;
    }
  }
  size_ = static_cast<std::uint32_t>(kept);
}

void StateDescription::copy_from(const StateDescription& other) {
  if (other.is_inline()) {
    std::copy(other.local_, other.local_ + other.size_, local_);
  } else {
    heap_ = new AtomId[other.size_];
    std::copy(other.heap_, other.heap_ + other.size_, heap_);
  }
  size_ = other.size_;
}

StateDescription::StateDescription(const StateDescription& other) {
  copy_from(other);
}

StateDescription::StateDescription(StateDescription&& other) noexcept {
  if (other.is_inline()) {
    std::copy(other.local_, other.local_ + other.size_, local_);
  } else {
    heap_ = other.heap_;
  }
  size_ = other.size_;
  other.size_ = 0;
}

StateDescription& StateDescription::operator=(const StateDescription& other) {
  if (this == &other) return *this;
  if (!other.is_inline()) {
    AtomId* copy = new AtomId[other.size_];  // allocate first: a failure leaves *this unchanged
    std::copy(other.heap_, other.heap_ + other.size_, copy);
    release();
    heap_ = copy;
    size_ = other.size_;
    return *this;
  }
  release();
  size_ = 0;
  copy_from(other);
  return *this;
}

StateDescription& StateDescription::operator=(StateDescription&& other) noexcept {
  if (this == &other) return *this;
  release();
  size_ = 0;
  if (other.is_inline()) {
    std::copy(other.local_, other.local_ + other.size_, local_);
  } else {
    heap_ = other.heap_;
  }
  size_ = other.size_;
  other.size_ = 0;
  return *this;
}

std::size_t StateDescription::hash() const {
  // FNV-1a over the ids: order-dependent, which is fine since the ids are sorted.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (AtomId a : atoms()) {
    h ^= a;
    h *= 0x100000001b3ULL;
  }
  return static_cast<std::size_t>(h);
}

std::string to_string(const StateDescription& description, const HerbrandBase& base) {
  if (description.empty()) return "⊤";
  std::string out;
  for (AtomId a : description.atoms()) {
    if (!out.empty()) out += " ∧ ";
    out += base.to_string(a);
  }
  return out;
}

}  // namespace rmdp::model
static_assert(sizeof(rmdp::model::StateDescription) == 48);
