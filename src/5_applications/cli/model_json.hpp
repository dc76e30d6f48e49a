#pragma once
// The JSON export of a compiled task (`rmdp compile -o`), schema in docs/model-json.md.

#include <iosfwd>

#include "rmdp/1_model/model/task.hpp"

namespace rmdp::cli {

/// Format name and version written in "format" / "format_version".
inline constexpr const char* model_json_format = "rmdp-model";
inline constexpr int model_json_version = 2;

/// Writes `task` as one JSON document (format "rmdp-model", format version 2) to `out`. Streams
/// element by element (one state, action or transition row per line), so memory stays proportional
/// to one row, not to the model. Does not flush or check `out`; the caller does.
void write_model_json(std::ostream& out, const model::Task& task);

}  // namespace rmdp::cli
