#pragma once
// The version of rmdp, and the git commit the library was built from. The numbers are the
// project's (CMakeLists.txt, project(rmdp VERSION ...); configuring fails when they disagree);
// the commit comes from a source file generated at every build, so that a new commit recompiles
// that one file.

namespace rmdp {

inline constexpr int version_major = 0;
inline constexpr int version_minor = 2;
inline constexpr int version_patch = 0;

/// "MAJOR.MINOR.PATCH", e.g. "0.2.0".
constexpr const char* version() noexcept {
  return "0.2.0";
}

/// The full commit hash (40 hexadecimal digits) of the source tree the library was built from, or
/// "unknown" when it was not built from a git checkout.
const char* git_commit() noexcept;

/// Whether that tree had changes to tracked files that were not committed (false when unknown).
bool git_tree_dirty() noexcept;

}  // namespace rmdp
