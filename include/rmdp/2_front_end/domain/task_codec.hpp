#pragma once
// A compact binary form of a checked domain and its compiled task, so that a compilation done in
// another process (the confined compile) can be handed back whole: the vocabulary once, shared by
// the domain and the model's Herbrand bases as in the original; the model's plain data, validated
// again by the TabularRmdp constructor on decoding. Fixed-width little-endian integers, IEEE
// doubles bit for bit; no versioning (both ends are the same build).

#include <string>
#include <string_view>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// A domain with one of its compiled tasks.
struct DomainTask {
  Domain domain;
  CompiledTask task;
};

std::string encode(const Domain& domain, const CompiledTask& task);

/// Inverse of encode. Throws rmdp::Error for bytes that encode() did not produce (cut short,
/// trailing bytes, an impossible count), model::ModelError if the model does not validate.
DomainTask decode(std::string_view bytes);

}  // namespace rmdp::domain
