#pragma once
// The markdown fragments the docs are spliced from (fragments.md; scripts/reproduce_docs.sh puts
// each between the markers of its name in docs/reproduction.md): blocks
//
//   <!-- begin generated NAME -->
//   ...tables...
//   <!-- end generated NAME -->
//
// `reproduction-*` for a study of one variant, `sensitivity-*` for several. Every number is the
// analysis's (summary.json's), so the bytes are a function of the study folder alone.

#include <string>
#include <vector>

#include "navigation_analysis.hpp"
#include "navigation_study.hpp"

namespace navigation_claims {

/// One analysed variant, as the outputs over several variants take it.
struct VariantResult {
  const NavigationStudy* study = nullptr;
  const Analysis* analysis = nullptr;
};

/// The names of the blocks each function writes, in order.
extern const std::vector<std::string> reproduction_blocks;
extern const std::vector<std::string> sensitivity_blocks;

/// reproduction-tasks, -figure1, -figure3, -figure4, -diagnostics, -claims.
std::string reproduction_fragments(const Analysis& analysis);

/// sensitivity-variants, -claims, -abstract-states, -usage, -criteria (columns V1, V2, ...).
std::string sensitivity_fragments(const std::vector<VariantResult>& variants);

}  // namespace navigation_claims
