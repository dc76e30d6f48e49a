#pragma once
// A study's output folder read back: the runs that are there and the ones that are missing, for
// `rmdp report` and for analyses of one's own (docs/experiments.md, "Output folder").

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// One finished run as its folder holds it.
struct StoredRun {
  std::string id;
  std::string part;
  Algorithm algorithm = Algorithm::s2l;
  std::size_t task = 0;  ///< index into StoredStudy::tasks
  std::string domain;    ///< the domain's name
  std::size_t run = 0;
  std::uint64_t seed = 0;
  Assignments swept;
  std::vector<SourceRun> sources;  ///< past policy j + 2 (1-based index past j+1) is sources[j]
  std::optional<double> optimal_value;  ///< V* of the task, when the run was evaluated
  std::size_t num_states = 0;
  std::size_t num_abstract_states = 0;
  std::size_t num_abstract_actions = 0;
  std::vector<agents::EpisodeStatistics> episodes;
  std::filesystem::path folder;
  bool has_abstract_policy = false;  ///< folder / "abstract_policy.json"
  bool has_q = false;                ///< folder / "q.csv"
};

struct StoredStudy {
  std::string name;
  std::vector<StudyTask> tasks;
  std::vector<StudyPart> parts;
  std::vector<StoredRun> runs;  ///< the finished ones, in the study's run order
  /// The runs of the study that have no folder: (id, part, task, run).
  struct Missing {
    std::string id;
    std::string part;
    std::size_t task = 0;
    std::size_t run = 0;
  };
  std::vector<Missing> missing;
  std::size_t ignored_folders = 0;  ///< run folders that are not part of the study
};

/// Reads dir/study.json and every dir/runs/<id>/ it lists. Throws rmdp::Error naming the file
/// (and line, for episodes.csv) when the folder is not a study's or a file is damaged.
StoredStudy load_stored_study(const std::filesystem::path& dir);

}  // namespace rmdp::experiment
