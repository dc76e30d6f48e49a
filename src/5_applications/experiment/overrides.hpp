#pragma once
// Overrides of an experiment file's keys (ExperimentOverride: a dotted key and a TOML value),
// applied to its TOML tree before it is read. Internal to the experiment module.

#include <vector>

#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment::detail {

/// Sets every override's key in `root`, in order (a later one wins), and records their names in
/// `places` so that a bad value is reported as the override's. Fails on a key that names no
/// place of the file, or a value that is not TOML.
void apply_overrides(toml::table& root, const std::vector<ExperimentOverride>& overrides,
                     TomlPlaces& places);

}  // namespace rmdp::experiment::detail
