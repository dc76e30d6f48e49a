# cmake -P script run by the package.subproject test (see CMakeLists.txt beside it):
#   1. configures subproject/, a project that includes the rmdp source tree with add_subdirectory
#      (its CMakeLists.txt checks that rmdp chose no build type, tests or install rules for it);
#   2. builds its one program, which links rmdp::learn, and runs it;
#   3. installs that build into a fresh prefix and requires it to hold only the program.
# Any failure is a FATAL_ERROR, i.e. a failed test. Everything is written below WORK_DIR.
cmake_minimum_required(VERSION 3.25)

include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")
require_variables(run_subproject_test.cmake RMDP_SOURCE_DIR CONSUMER_SOURCE_DIR WORK_DIR
  CONSUMER_GENERATOR CONSUMER_CXX_COMPILER)

set(build "${WORK_DIR}/build")
set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${build}" "${prefix}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# 1. Configure. The compiler launcher of the including build (ccache) is reused when it has one.
set(launcher_args)
if(DEFINED CONSUMER_CXX_LAUNCHER AND NOT CONSUMER_CXX_LAUNCHER STREQUAL "")
  set(launcher_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CONSUMER_CXX_LAUNCHER}")
endif()
run_step("configuring the subproject consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${build}"
  -G "${CONSUMER_GENERATOR}" "-DCMAKE_CXX_COMPILER=${CONSUMER_CXX_COMPILER}" ${launcher_args}
  "-DRMDP_SOURCE_DIR=${RMDP_SOURCE_DIR}")

# 2. Build the one program (and the rmdp libraries it links), then run it.
run_step("building the subproject consumer" "${CMAKE_COMMAND}" --build "${build}"
  --target subproject_consumer)
find_program(consumer_exe subproject_consumer PATHS "${build}" NO_DEFAULT_PATH NO_CACHE)
if(NOT consumer_exe)
  message(FATAL_ERROR "subproject_consumer not found in ${build}")
endif()
run_step("running the subproject consumer" "${consumer_exe}")
message(STATUS "subproject consumer output: ${step_output}")
if(NOT step_output MATCHES "^subproject ok ")
  message(FATAL_ERROR "unexpected subproject consumer output:\n${step_output}")
endif()

# 3. Install: the consumer's program only, nothing of rmdp (no headers, libraries, package files
# or the rmdp program).
run_step("cmake --install" "${CMAKE_COMMAND}" --install "${build}" --prefix "${prefix}")
file(GLOB_RECURSE installed RELATIVE "${prefix}" "${prefix}/*")
if(NOT installed STREQUAL "bin/subproject_consumer")
  message(FATAL_ERROR "installing the including project installed '${installed}', expected only "
                      "bin/subproject_consumer")
endif()
message(STATUS "subproject test passed")
