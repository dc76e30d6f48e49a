#pragma once
// The checked description of an experiment file from its TOML tree. Internal to the experiment
// module.

#include <filesystem>

#include "experiment_description.hpp"
#include "toml_reading.hpp"

namespace rmdp::experiment::detail {

/// Reads and checks every key of `root` (the file `file`, overrides applied); fails with an
/// ExperimentFileError at the first problem. Domain files are hashed here. References between
/// parts are checked when the study is expanded.
ExperimentDescription read_description(const std::filesystem::path& file, const toml::table& root,
                                       const TomlPlaces& places);

}  // namespace rmdp::experiment::detail
