rmdp_add_library(core
  SOURCES core/vocabulary.cpp core/herbrand_base.cpp core/state_description.cpp
          core/tabular_rmdp.cpp core/tabular_environment.cpp core/atomic_file.cpp
  DEPENDS Boost::headers)

# OS-level confinement of untrusted work (a forked child under seccomp and resource limits).
# libseccomp from Debian's libseccomp-dev, found through pkg-config (also by the installed package).
find_package(PkgConfig REQUIRED)
pkg_check_modules(RMDP_SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
rmdp_add_library(confinement
  SOURCES confinement/confinement.cpp
  PRIVATE_DEPENDS PkgConfig::RMDP_SECCOMP)

rmdp_add_library(learn
  SOURCES learn/q_function.cpp learn/eligibility_traces.cpp learn/policies.cpp learn/sarsa_lambda.cpp
  DEPENDS rmdp::core Eigen3::Eigen)

rmdp_add_library(eval
  SOURCES eval/policy_evaluation.cpp eval/value_iteration.cpp
  DEPENDS rmdp::core rmdp::learn Eigen3::Eigen)

rmdp_add_library(gridworld
  SOURCES gridworld/gridworld.cpp
  DEPENDS rmdp::core)

rmdp_add_library(dsl
  SOURCES dsl/parser.cpp dsl/source.cpp dsl/ast.cpp dsl/files.cpp
  DEPENDS rmdp::core)

# The embedded SWI-Prolog engine. Its Prolog half (kb/kb_runtime.pl) is compiled in as a string.
find_package(SWIPL 9 CONFIG REQUIRED)
find_package(Threads REQUIRED)
set(RMDP_KB_RUNTIME_PL "${CMAKE_CURRENT_SOURCE_DIR}/kb/kb_runtime.pl")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${RMDP_KB_RUNTIME_PL}")
file(READ "${RMDP_KB_RUNTIME_PL}" _rmdp_kb_runtime)
string(FIND "${_rmdp_kb_runtime}" ")__rmdp_pl__" _rmdp_kb_bad)
if(NOT _rmdp_kb_bad EQUAL -1)
  message(FATAL_ERROR "kb_runtime.pl must not contain the raw-string delimiter )__rmdp_pl__")
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc.tmp"
     "R\"__rmdp_pl__(${_rmdp_kb_runtime})__rmdp_pl__\"\n")
file(COPY_FILE "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc.tmp"
     "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc" ONLY_IF_DIFFERENT)
rmdp_add_library(kb
  SOURCES kb/engine.cpp
  DEPENDS rmdp::core
  PRIVATE_DEPENDS swipl::libswipl Threads::Threads)
target_include_directories(rmdp_kb PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_compile_definitions(rmdp_kb PRIVATE RMDP_SWIPL_EXECUTABLE="${SWIPL_EXECUTABLE}")

rmdp_add_library(domain
  SOURCES domain/checker.cpp domain/compiler.cpp domain/kb_messages.cpp domain/prolog_text.cpp
          domain/reachability.cpp domain/task_codec.cpp domain/confined_compile.cpp
  DEPENDS rmdp::core rmdp::dsl rmdp::kb rmdp::confinement)

add_subdirectory(cli)

rmdp_add_library(abstraction
  SOURCES abstraction/settings.cpp abstraction/abstract_state.cpp abstraction/canonical.cpp
          abstraction/abstraction.cpp abstraction/verification.cpp
  DEPENDS rmdp::core)

# Abstract policy files (S2L-RL transfer). nlohmann_json is found here again: the find_package of
# src/cli is local to that directory.
find_package(nlohmann_json 3 REQUIRED)
rmdp_add_library(transfer
  SOURCES transfer/policy_file.cpp
  DEPENDS rmdp::abstraction rmdp::learn
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)

# The navigation map read in C++, policies as arrows on it, and its pictures (ASCII; PNG/SVG drawn
# by the gnuplot program at run time, so no image library is linked).
rmdp_add_library(navigation
  SOURCES navigation/grid_map.cpp navigation/arrows.cpp navigation/render.cpp
  DEPENDS rmdp::core rmdp::abstraction rmdp::eval rmdp::transfer
  PRIVATE_DEPENDS rmdp::agents)

# The learners over an abstraction: active and passive abstraction, S2L-RL (Algorithms 2-4).
rmdp_add_library(agents
  SOURCES agents/episode_statistics.cpp agents/policy_selector.cpp agents/passive_abstraction.cpp
          agents/active_abstraction.cpp agents/s2l_rl.cpp agents/evaluation.cpp
  DEPENDS rmdp::core rmdp::learn rmdp::eval rmdp::abstraction rmdp::transfer)

# Repeated runs of one agent on one task, on J threads (issue 5).
rmdp_add_library(experiment
  SOURCES experiment/experiment.cpp experiment/output.cpp
  DEPENDS rmdp::agents rmdp::transfer
  PRIVATE_DEPENDS Threads::Threads $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
