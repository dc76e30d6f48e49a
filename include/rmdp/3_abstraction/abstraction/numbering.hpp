#pragma once
// The numbers users see for abstract states and actions. The library's ids are 0-based indices;
// every output a user reads (text listings, the verifier's counterexamples, JSON, dot graphs,
// pictures) numbers σ and α from 1, through these functions only, so that σ5 means the same
// abstract state wherever it is printed.

#include <cstddef>
#include <string>

#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"

namespace rmdp::abstraction {

/// The number users see for the abstract state (or action) with this id: id + 1.
constexpr std::size_t display_number(AbstractStateId id) {
  return std::size_t{id} + 1;
}

/// "σN", N = display_number(sigma).
inline std::string sigma_label(AbstractStateId sigma) {
  return "σ" + std::to_string(display_number(sigma));
}

/// "αN", N = display_number(alpha).
inline std::string alpha_label(AbstractActionId alpha) {
  return "α" + std::to_string(display_number(alpha));
}

}  // namespace rmdp::abstraction
