# Layer base: errors, ids, seeded random draws, atomic publication of files, the version, and
# OS-level confinement of untrusted work.

# The version numbers of include/rmdp/0_base/base/version.hpp are the project's.
file(READ "${PROJECT_SOURCE_DIR}/include/rmdp/0_base/base/version.hpp" rmdp_version_header)
foreach(part major minor patch)
  string(TOUPPER "${part}" upper)
  if(NOT rmdp_version_header MATCHES "version_${part} = ${PROJECT_VERSION_${upper}};")
    message(FATAL_ERROR "include/rmdp/0_base/base/version.hpp: version_${part} is not "
      "${PROJECT_VERSION_${upper}}, the project's (CMakeLists.txt, project(rmdp VERSION ${PROJECT_VERSION}))")
  endif()
endforeach()
if(NOT rmdp_version_header MATCHES "return \"${PROJECT_VERSION}\";")
  message(FATAL_ERROR "include/rmdp/0_base/base/version.hpp: version() does not return \"${PROJECT_VERSION}\"")
endif()

# rmdp::git_commit(): a source generated at every build (cmake/git_commit.cmake), rewritten only
# when the commit or the dirty state changed, so a new commit recompiles this one file.
set(rmdp_git_commit_source "${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp")
add_custom_target(rmdp_git_commit
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DOUTPUT=${rmdp_git_commit_source}"
    -P "${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake"
  BYPRODUCTS "${rmdp_git_commit_source}" VERBATIM)
rmdp_add_library(base LAYER base
  SOURCES base/atomic_file.cpp "${rmdp_git_commit_source}")
add_dependencies(rmdp_base rmdp_git_commit)

# A forked child under seccomp and resource limits. libseccomp from Debian's libseccomp-dev, found
# through pkg-config (also by the installed package).
rmdp_add_library(confinement LAYER base
  SOURCES confinement/confinement.cpp confinement/confined_child.cpp confinement/system_call_filter.cpp
          confinement/result_frames.cpp
  PEERS base
  DEPENDS rmdp::base
  PRIVATE_DEPENDS PkgConfig::RMDP_SECCOMP)
