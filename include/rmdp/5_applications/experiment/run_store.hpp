#pragma once
// A study's output folder as the runner writes it: study.json, and run folders that appear whole
// or not at all (docs/experiments.md, "The output folder").
//
// A run folder is written as runs/.tmp-<id>-<host>-<pid>-<n>/ (every file fsync-ed, run.json
// last), then renamed to runs/<id>/ and runs/ fsync-ed: a folder runs/<id>/ is always complete.
// The host in the temporary's name keeps a process on one machine of a cluster from removing the
// temporary of a live process on another machine that shares the folder.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {

/// The study's manifest (study.json): name, experiment file, resolved experiment, seed, tasks,
/// parts and runs. Pretty-printed JSON; a deterministic function of the study.
std::string study_manifest_json(const Study& study);

/// out/runs/<id>.
std::filesystem::path run_folder(const std::filesystem::path& out, const std::string& id);

/// True when out/runs/<id>/ exists: a run folder is only ever there complete.
bool run_is_finished(const std::filesystem::path& out, const std::string& id);

/// Checks, before any work, that `out` can hold `study`: a folder in which files can be written
/// (or one that can be created), whose study.json, when there, is this study's. Unless
/// `new_study`, a study.json of another experiment (another name) or of a changed one (another
/// resolved experiment) is refused, naming the folder and, for a changed one, the first field
/// that changed. Creates nothing. Throws rmdp::Error.
void check_study_folder(const Study& study, const std::filesystem::path& out, bool new_study);

/// Creates out/ and out/runs/, writes study.json (atomically) when it is absent or differs from
/// the study's, and removes the run temporaries of dead processes. Call after check_study_folder.
void open_study_folder(const Study& study, const std::filesystem::path& out);

/// Removes out/runs/.tmp-* folders left by processes of this host that no longer run (and those
/// of other hosts older than a day); returns how many were removed.
std::size_t remove_stale_run_temporaries(const std::filesystem::path& out);

/// One file of a run folder: `write` creates the file at the path it is given (which does not
/// exist yet); the store fsyncs it.
struct RunFile {
  std::string name;
  std::function<void(const std::filesystem::path&)> write;
};

/// A RunFile whose content is `content`.
RunFile text_file(std::string name, std::string content);

/// Publishes out/runs/<id>/ holding `files`, written in order into a temporary folder (list the
/// commit record, run.json, last) and renamed into place. Returns false, leaving the existing
/// folder as it is, when another process published the same run meanwhile. On any error the
/// temporary is removed and rmdp::Error names the file.
bool publish_run(const std::filesystem::path& out, const std::string& id,
                 const std::vector<RunFile>& files);

}  // namespace rmdp::experiment
