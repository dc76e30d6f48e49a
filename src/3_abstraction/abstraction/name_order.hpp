#pragma once
// The order of names that canonical forms and printed DNFs depend on. Not installed.

#include <cstdint>
#include <string_view>
#include <vector>

#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction::detail {

/// Natural comparison of names (`c2` < `c10`), ties broken bytewise; a strict weak order.
bool natural_less(std::string_view a, std::string_view b);

/// Ranks of names: the only order canonical forms depend on (stable across the tasks of a domain
/// and across vocabularies that share names). Natural order: digit runs compare as numbers.
struct NameOrder {
  explicit NameOrder(const model::Vocabulary& vocabulary);
  std::vector<std::uint32_t> predicate_rank, constant_rank, type_rank;
};

}  // namespace rmdp::abstraction::detail
