# Layer base: errors, ids, seeded random draws, atomic publication of files, and OS-level
# confinement of untrusted work.
rmdp_add_library(base LAYER base
  SOURCES base/atomic_file.cpp base/program.cpp)

# A forked child under seccomp and resource limits. libseccomp from Debian's libseccomp-dev, found
# through pkg-config (also by the installed package).
rmdp_add_library(confinement LAYER base
  SOURCES confinement/confinement.cpp confinement/confined_child.cpp confinement/system_call_filter.cpp
          confinement/result_frames.cpp
  PEERS base
  DEPENDS rmdp::base
  PRIVATE_DEPENDS PkgConfig::RMDP_SECCOMP)
