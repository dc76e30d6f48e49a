#pragma once
// The tidy table of every episode of every finished run of a stored study, and the CSV writing
// shared by the report's tables.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace rmdp::experiment {

/// A CSV field: as it is, or quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);

/// A number in its shortest round-trip form; NaN as an empty field.
std::string csv_number(double value);

/// The names of the task parameters over every task, in the order of their first appearance.
std::vector<std::string> task_parameter_names(const StoredStudy& study);

/// The names of the swept parameters over every part, in the order of their first appearance.
std::vector<std::string> swept_parameter_names(const StoredStudy& study);

/// runs.csv: "domain,task.<parameter>...,part,algorithm,param.<swept>...," followed by the columns
/// of episodes_csv_header (run, seed, episode, ...); one row per run x episode, runs in study
/// order. A parameter a task or part does not have is an empty field.
void write_runs_csv(std::ostream& out, const StoredStudy& study);

}  // namespace rmdp::experiment
