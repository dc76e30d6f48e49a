#include "rmdp/1_model/model/state_description.hpp"

#include "rmdp/1_model/model/herbrand_base.hpp"

namespace rmdp::model {

StateDescription::StateDescription(std::span<const AtomId> atoms)
    : atoms_(atoms.begin(), atoms.end()) {
  std::sort(atoms_.begin(), atoms_.end());
  atoms_.erase(std::unique(atoms_.begin(), atoms_.end()), atoms_.end());
}

std::size_t StateDescription::hash() const {
  // FNV-1a over the ids: order-dependent, which is fine since the ids are sorted.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (AtomId a : atoms_) {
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
