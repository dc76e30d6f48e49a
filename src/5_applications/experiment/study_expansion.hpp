#pragma once
// A checked experiment description expanded into its study: tasks, parts, and every run with its
// seed, transfer sources, stage and id. Internal to the experiment module.

#include <functional>

#include "experiment_description.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment::detail {

/// Reads the other experiment file a transfer names (the caller guards against cycles).
using ReadOtherStudy = std::function<const Study&(const TransferDescription&)>;

/// The study of `d`: fails with an ExperimentFileError on a bad transfer reference.
Study expand_study(ExperimentDescription d, const ReadOtherStudy& read_other);

/// Study::resolved_json of a description (with the save flags expansion adds).
std::string resolved_experiment_json(const ExperimentDescription& d);

}  // namespace rmdp::experiment::detail
