#pragma once
// The outputs of a study with several variants that stand at the top of -o, beside the variants'
// folders: variants.csv, report.txt and summary.json, the variants side by side.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "navigation_fragments.hpp"

namespace navigation_claims {

/// Tidy: variant,label,claim,holds,figures; one row per variant x claim, then x criterion.
std::string variants_csv(const std::vector<VariantResult>& variants);

/// The claims, criteria, |S_ab| and usage per variant, as text; `command` as in the variants'.
std::string overview_report(const std::vector<VariantResult>& variants, const std::string& command);

/// summary.json of the study: format, command, and per variant its settings, folder, claims and
/// criteria (`variants`).
nlohmann::json overview_summary(const std::vector<VariantResult>& variants,
                                const std::string& command);

/// The `variants` entry of one variant (also in a single-variant study's summary.json).
nlohmann::json variant_entry(const VariantResult& variant, const std::string& folder);

}  // namespace navigation_claims
