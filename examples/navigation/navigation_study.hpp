#pragma once
// The navigation study's output folder (examples/navigation/navigation.toml, run by `rmdp run`)
// read back for the claims check: per variant (navigation_variants.hpp) the five learners' runs per
// task, the compiled tasks, and how the past policies matched each target task.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "navigation_variants.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace navigation_claims {

/// The settings the study's runs were made with, as their run.json files record them.
struct StudySettings {
  std::size_t runs_per_task = 0;
  std::size_t episodes = 0;
  std::size_t max_steps = 0;
  std::uint64_t seed = 0;
  std::size_t eval_every = 0;  ///< of the abstract learners (Figure 1)
  double epsilon = 0.0;
  double learning_rate = 0.0;
  double discount = 0.0;
  double trace_decay = 0.0;
  double trace_cutoff = 0.0;
  double initial_q = 0.0;
  double temperature_step = 0.0;
  double tau0_without_reuse = 0.0;
  double tau0_with_reuse = 0.0;
  rmdp::abstraction::AbstractionSettings abstraction;
};

/// One task of a variant: the compiled goal (shared by the variants) and its abstraction under the
/// variant's settings (which refers to the model, so neither moves).
struct Task {
  std::string goal;
  const rmdp::domain::CompiledTask& compiled;
  rmdp::abstraction::Abstraction abstraction;
  double optimal_value = 0.0;  ///< V*, as the evaluated runs record it
  Task(std::string g, const rmdp::domain::CompiledTask& c,
       const rmdp::abstraction::AbstractionSettings& settings);
};

/// One finished run and what its run.json and provenance.json add to the stored episodes.
struct AgentRun {
  const rmdp::experiment::StoredRun* stored = nullptr;
  std::size_t task = 0;               ///< index into the variant's tasks
  std::vector<double> policy_values;  ///< S2L-RL's final W_j
  std::vector<std::size_t> policy_counts;
  double wall_seconds = 0.0;
};

/// How one target task's past policies matched it, averaged over runs.
struct BindSummary {
  std::size_t target = 0;       ///< index into the variant's tasks
  std::string source;           ///< its goal; with the source's variant when that is another one
  double matched_states = 0.0;  ///< file entries that are sigmas of the target
  double known_states = 0.0;    ///< target sigmas with advice
  double dropped_actions = 0.0;
  std::size_t target_states = 0;
  double value = 0.0;  ///< V^pi on the target of the past policy followed greedily (no epsilon)
};

/// One variant of the study, with everything the analysis needs.
struct NavigationStudy {
  std::filesystem::path folder;
  /// The domain file the tasks are compiled from: the study's, or the one the caller names.
  std::filesystem::path domain_file;
  Variant variant;
  std::size_t num_variants = 1;  ///< of the study
  std::size_t num_runs = 0;      ///< the variant's
  StudySettings settings;
  std::vector<std::unique_ptr<Task>> tasks;
  /// runs[agent]: task-major, then run number (the paper's "150 executions").
  std::array<std::vector<AgentRun>, num_agents> runs;
  std::vector<BindSummary> binds;  ///< per target, per source in task order
  /// V^pi of each target's own S2L-RL abstract policy at the end, mean over runs.
  std::vector<double> own_abstract_value;
  /// Sarsa(lambda) and the concrete level of Abs-passive agree on every episode's steps and return.
  bool sarsa_equals_passive_concrete = false;
  std::array<double, num_agents> seconds{};  ///< the parts' learning time summed over runs
  double load_seconds = 0.0;                 ///< reading the folder, compiling, binding

  std::vector<const rmdp::experiment::StoredRun*> runs_of(Agent a) const;
};

/// A study read back: its stored runs, the compiled tasks and the variants that refer to both
/// (moving it keeps them valid).
struct LoadedStudy {
  rmdp::experiment::StoredStudy stored;
  std::vector<std::unique_ptr<rmdp::domain::CompiledTask>> compiled;  ///< per study task, or null
  std::vector<NavigationStudy> variants;
};

/// Reads the study in `folder` (written by `rmdp run` from navigation.toml or a file with the same
/// parts), compiles its tasks and binds the reuse runs' past policies to their targets, per
/// variant. The tasks are compiled from `domain_file` when it is given, else from the study's
/// domain file, found relative to where the experiment file was when the study ran (its runs'
/// provenance.json). With `only_variant` (a label or a column name such as "V2") only that variant
/// is read. Throws rmdp::Error when the folder is not such a study, runs are missing (naming how
/// many), a variant is incomplete, `only_variant` names none, or a task no longer compiles to the
/// study's.
LoadedStudy load_navigation_study(const std::filesystem::path& folder,
                                  const std::filesystem::path& domain_file = {},
                                  const std::string& only_variant = {});

}  // namespace navigation_claims
