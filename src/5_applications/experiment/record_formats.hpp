#pragma once
// The names and versions of the records a study folder holds (study.json, run.json,
// provenance.json, the report's summary.json), and the one check their readers make of them.
// Schemas: docs/schemas/<kind>.schema.json. Not installed.

#include <string>

#include <nlohmann/json.hpp>

namespace rmdp::experiment {

/// A record kind: "format" is `name`, "format_version" at most `version`. The records written
/// before "format_version" existed had "format": `previous` ("rmdp-run/1") and no version; their
/// keys are those of version 1 of the current format, so readers accept them.
struct RecordFormat {
  const char* name;
  int version;
  const char* previous;
};

inline constexpr RecordFormat study_format{"rmdp-study", 2, "rmdp-study/1"};
inline constexpr RecordFormat run_format{"rmdp-run", 2, "rmdp-run/1"};
inline constexpr RecordFormat provenance_format{"rmdp-run-provenance", 2, "rmdp-run-provenance/1"};
inline constexpr RecordFormat report_format{"rmdp-report", 2, "rmdp-report/1"};

/// Why `record` is not of `format` (naming the key), or "" when it is.
template <typename Json>
std::string record_format_problem(const Json& record, const RecordFormat& format) {
  if (!record.is_object()) return "the file is not a JSON object";
  const auto name = record.find("format");
  if (name == record.end()) return "there is no \"format\"";
  if (*name == format.previous) return {};
  if (*name != format.name)
    return std::string("\"format\" must be \"") + format.name + "\", got " + name->dump();
  const auto version = record.find("format_version");
  if (version == record.end()) return "there is no \"format_version\"";
  if (!version->is_number_integer() || *version < 1)
    return "\"format_version\" must be an integer of at least 1, got " + version->dump();
  if (*version > format.version)
    return "\"format_version\" " + version->dump() + " is newer than this build reads (up to " +
           std::to_string(format.version) + ")";
  return {};
}

}  // namespace rmdp::experiment
