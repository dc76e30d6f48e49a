#pragma once
// Output files that appear complete or not at all (docs/security.md, "Outputs").
//
// Targets: a target that exists must be a regular file. Symbolic links, folders, FIFOs, devices
// and sockets are refused, never replaced: renaming over `/dev/null` or over a link would swap a
// special file for a regular one, and following a link would let whoever planted it choose where
// the output goes.
//
// Temporaries are `TARGET.rmdp.tmp-<pid>-<n>` beside the target. A run that is killed leaves its
// temporary behind; the next write of the same target removes every such temporary whose process
// no longer exists (only regular files owned by the current user are removed).

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace rmdp {

using FileWriter = std::function<void(std::ostream&)>;

/// Checks what can be known before any work: `target` is not empty, is absent or a regular file
/// (not a link, folder, FIFO, device or socket), and a file can be created in its folder (probed by
/// creating and removing a temporary). Throws rmdp::Error `cannot write "TARGET": REASON`.
void check_output_file(const std::filesystem::path& target);

/// Checks that `dir` can hold output files: not empty; if it exists, a folder (a link to one is
/// followed) in which a file can be created; otherwise its nearest existing ancestor is a folder
/// in which the missing ones can be created. Creates nothing. Throws rmdp::Error naming `dir`.
void check_output_folder(const std::filesystem::path& dir);

/// Writes a file atomically: `write` fills a new temporary beside `target`, which is flushed,
/// checked, fsync-ed and renamed over `target`; the folder is fsync-ed after the rename. Stale
/// temporaries of `target` left by dead processes are removed first. On any error (a non-regular
/// target, the temporary cannot be created, `write` throws or leaves the stream failed, fsync or
/// the rename fails) the temporary is removed, `target` is left as it was, and rmdp::Error (or what
/// `write` threw) propagates; the message names `target` and the reason.
void write_file_atomically(const std::filesystem::path& target, const FileWriter& write);

/// One file of a set published together.
struct FileToWrite {
  std::filesystem::path target;
  FileWriter write;
};

/// Publishes files that belong together; the last one is the set's commit record. Every file is
/// first written to its temporary and fsync-ed (any failure there changes nothing). Then the old
/// commit record is removed, the other files are renamed into place, and the commit record last.
/// So a commit record only ever stands next to the files of its own set: a run killed part way
/// leaves no commit record (and possibly a mixture of old and new other files), never a record
/// beside another run's files. Throws like write_file_atomically, naming the file that failed.
void write_files_together(const std::vector<FileToWrite>& files);

/// The prefix of the temporaries of `target` (its file name followed by ".rmdp.tmp-").
std::string temporary_prefix(const std::filesystem::path& target);

}  // namespace rmdp
