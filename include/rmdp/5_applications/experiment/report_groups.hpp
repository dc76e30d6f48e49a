#pragma once
// The runs of a stored study grouped as the report aggregates them: per task (and every task of a
// domain together) x part x grid point of the part's swept parameters (docs/experiments.md,
// "The report").

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace rmdp::experiment {

struct RunGroup {
  std::string domain;                  ///< the domain's name
  std::optional<std::size_t> task;     ///< nullopt: every task of the domain
  const StudyPart* part = nullptr;     ///< points into the StoredStudy
  std::size_t point = 0;               ///< the grid point's number within its part (0, 1, ...)
  Assignments swept;                   ///< the part's swept parameters at this grid point
  std::vector<const StoredRun*> runs;  ///< in the study's run order
};

/// The domain name of each task: its runs' record of it, else the domain file's stem (a task whose
/// runs are all missing).
std::vector<std::string> task_domains(const StoredStudy& study);

/// "goal=4 size=3" (the task's parameters), or "task N" for a task without parameters.
std::string task_label(const StudyTask& task);

/// "p=1 q=2": a grid point's assignments; empty for none.
std::string assignments_label(const Assignments& assignments);

/// Every group with at least one finished run: domains in the order of their first task; within
/// one, each task in study order and then (for a domain of more than one task) all of them;
/// within that, parts in study order and grid points in the order of their first run. Grid points
/// are numbered per part over the whole study, so a point has one number on every task.
std::vector<RunGroup> group_runs(const StoredStudy& study);

}  // namespace rmdp::experiment
