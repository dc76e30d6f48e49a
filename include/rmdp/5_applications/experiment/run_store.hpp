#pragma once
// A study's output folder as the runner writes it: study.json, and run folders that appear whole
// or not at all (docs/experiments.md, "The output folder").
//
// A run folder is written as runs/.tmp-<id>-<host>-<pid>-<n>/ (run.json last), then renamed to
// runs/<id>/: a process that dies at any moment leaves either the whole folder or a temporary,
// never a partial runs/<id>/. With `sync` every file and both folders are also fsync-ed, so that
// the folder survives a power loss whole; without it (the default of a study: a fsync costs
// milliseconds on a virtual disk, more than a short run takes) the kernel writes it back later,
// and a folder that a power loss left with an empty file is found on resume and run again
// (run_folder_complete). The host in the temporary's name keeps a process on one machine of a
// cluster from removing the temporary of a live process on another machine sharing the folder.

#include <cstddef>
#include <filesystem>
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

/// Whether the run folder out/runs/<id>/ holds a non-empty run.json whose "files" are all there
/// and non-empty: what a power loss before the kernel wrote the folder back can break. A folder
/// that fails this is not a finished run.
bool run_folder_complete(const std::filesystem::path& out, const std::string& id);

/// Removes out/runs/<id>/ (a folder run_folder_complete refused), first renaming it to a
/// temporary so that it is never seen half-removed.
void remove_run_folder(const std::filesystem::path& out, const std::string& id);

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

/// One file of a run folder and its content.
struct RunFile {
  std::string name;
  std::string content;
};

/// Publishes out/runs/<id>/ holding `files`, written in order into a temporary folder (list the
/// commit record, run.json, last) and renamed into place; with `sync`, every file and both
/// folders are fsync-ed. Returns false, leaving the existing folder as it is, when another process
/// published the same run meanwhile. On any error the temporary is removed and rmdp::Error names
/// the file.
bool publish_run(const std::filesystem::path& out, const std::string& id,
                 const std::vector<RunFile>& files, bool sync);

}  // namespace rmdp::experiment
