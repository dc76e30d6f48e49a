#pragma once
// The [defaults] table and the [[algorithm]] entries of an experiment file. Internal to the
// experiment module.

#include "experiment_description.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment::detail {

/// Reads every algorithm entry of `root` into d.parts, defaults filled in ([defaults], then the
/// [experiment] table's episodes and max_steps, then the learners' own).
void read_parts(const toml::table& root, const TomlPlaces& places, ExperimentDescription& d);

}  // namespace rmdp::experiment::detail
