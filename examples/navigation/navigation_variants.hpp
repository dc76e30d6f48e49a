#pragma once
// The variants of a navigation study: the runs grouped by what they share besides the goal. A
// variant is one assignment of the task parameters other than `goal` (as the tasks write them)
// and one grid point of the parts (their swept settings), with the runs of all five parts on every
// goal of it. navigation.toml has one variant; a sensitivity study has several.

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace navigation_claims {

/// The study's parts, by the names navigation.toml gives them.
enum Agent : std::size_t { sarsa, active, passive, s2l, reuse, num_agents };
inline constexpr std::array<const char*, num_agents> agent_id{"sarsa", "abs_active", "abs_passive",
                                                              "s2l", "s2l_reuse"};

struct Variant {
  /// Short and stable: the task parameters and swept settings that differ from their defaults,
  /// "name=value" joined by commas in that order, or "default"; also the variant's folder name.
  std::string label;
  std::string column;                             ///< "V1", "V2", ... in the variants' order
  rmdp::experiment::Assignments task_parameters;  ///< as the tasks write them, without goal
  rmdp::experiment::Assignments swept;            ///< the parts' swept settings at this point
  std::vector<std::size_t> tasks;                 ///< indices into the study's tasks
  /// Per part: its runs on the variant's tasks, task-major (study task order), then run number.
  std::array<std::vector<const rmdp::experiment::StoredRun*>, num_agents> runs;
};

/// The variants of `study` in the order of their tasks, then of their grid points. A variant's
/// grid point is one grid point of each part, merged where the parts sweep the same key with the
/// same value; a run belongs to the variant of its task's parameters (compared exactly) whose grid
/// point includes the run's swept settings (a part that sweeps nothing serves every point).
/// `parameter_defaults` (name -> the domain's default) and the abstraction settings' defaults are
/// left out of labels. Throws rmdp::Error naming the variant when one lacks a part, a goal of the
/// others, or runs.
std::vector<Variant> group_variants(const rmdp::experiment::StoredStudy& study,
                                    const std::filesystem::path& folder,
                                    const std::map<std::string, std::string>& parameter_defaults);

/// The task parameters' defaults declared in a domain file (`parameter NAME : TYPE = DEFAULT;`),
/// read by the parser alone (no Prolog is run).
std::map<std::string, std::string> parameter_defaults(const std::filesystem::path& domain_file);

/// "name=value, name=value" of the task parameters and swept settings, "the defaults" if none.
std::string settings_text(const Variant& v);

/// The goal of a study task ("" when it has none).
std::string goal_of(const rmdp::experiment::StudyTask& task);

}  // namespace navigation_claims
