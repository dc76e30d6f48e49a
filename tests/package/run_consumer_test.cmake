# cmake -P script run by the package.consumer test (see CMakeLists.txt beside it):
#   1. cmake --install <build dir> --prefix <WORK_DIR>/prefix (fresh every run);
#   2. checks the installed tree: headers, libraries, config + version files, clean export set;
#   3. configures, builds and runs consumer/ against the prefix with the same compiler;
#   4. checks the program's output.
# Any failure is a FATAL_ERROR, i.e. a failed test. Everything is written below WORK_DIR (in the
# build folder), never into the source tree.
cmake_minimum_required(VERSION 3.25)

include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")
require_variables(run_consumer_test.cmake RMDP_BUILD_DIR RMDP_VERSION CONSUMER_SOURCE_DIR WORK_DIR
  CONSUMER_GENERATOR CONSUMER_CXX_COMPILER)

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${prefix}" "${consumer_build}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# 1. Install.
install_rmdp("${prefix}")

# 2. The installed tree.
file(GLOB_RECURSE config_files "${prefix}/*/rmdpConfig.cmake")
list(LENGTH config_files n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one installed rmdpConfig.cmake under ${prefix}, found: ${config_files}")
endif()
get_filename_component(package_dir "${config_files}" DIRECTORY)
get_filename_component(libdir "${package_dir}/../.." ABSOLUTE)
foreach(f rmdpConfigVersion.cmake rmdpTargets.cmake)
  if(NOT EXISTS "${package_dir}/${f}")
    message(FATAL_ERROR "not installed: ${package_dir}/${f}")
  endif()
endforeach()
foreach(header 1_model/model/tabular_rmdp.hpp 1_model/model/tabular_environment.hpp
               4_learning/learn/sarsa_lambda.hpp 4_learning/eval/value_iteration.hpp
               2_front_end/gridworld/gridworld.hpp)
  if(NOT EXISTS "${prefix}/include/rmdp/${header}")
    message(FATAL_ERROR "header not installed: ${prefix}/include/rmdp/${header}")
  endif()
endforeach()
foreach(module base model learn eval gridworld)
  file(GLOB lib "${libdir}/librmdp_${module}.*")
  if(NOT lib)
    message(FATAL_ERROR "library rmdp_${module} not installed in ${libdir}")
  endif()
endforeach()

# The export set must only name rmdp's own targets and found dependencies: the build-only
# interface targets (warnings, sanitizers) and build-tree paths must not leak into it.
file(GLOB target_files "${package_dir}/rmdpTargets*.cmake")
get_filename_component(source_root "${CONSUMER_SOURCE_DIR}/../../.." ABSOLUTE)
foreach(f IN LISTS target_files)
  file(READ "${f}" content)
  foreach(bad rmdp_warnings rmdp_sanitizers -fsanitize "${source_root}/" "${RMDP_BUILD_DIR}/")
    string(FIND "${content}" "${bad}" pos)
    if(NOT pos EQUAL -1)
      message(FATAL_ERROR "installed ${f} mentions '${bad}'")
    endif()
  endforeach()
endforeach()

# The version file: SameMinorVersion, so this major.minor (and this exact version) match; the
# previous and the next minor, and the next major, do not.
function(check_version requested expected)
  set(PACKAGE_FIND_VERSION "${requested}")
  string(REPLACE "." ";" parts "${requested}")
  list(GET parts 0 PACKAGE_FIND_VERSION_MAJOR)
  list(GET parts 1 PACKAGE_FIND_VERSION_MINOR)
  set(PACKAGE_FIND_VERSION_COUNT 2)
  set(CMAKE_SIZEOF_VOID_P 8)
  unset(PACKAGE_VERSION_COMPATIBLE)
  include("${package_dir}/rmdpConfigVersion.cmake")
  if(NOT PACKAGE_VERSION STREQUAL RMDP_VERSION)
    message(FATAL_ERROR "installed package version ${PACKAGE_VERSION}, project version ${RMDP_VERSION}")
  endif()
  if((expected AND NOT PACKAGE_VERSION_COMPATIBLE) OR (NOT expected AND PACKAGE_VERSION_COMPATIBLE))
    message(FATAL_ERROR "version ${PACKAGE_VERSION}: compatibility with requested ${requested} "
                        "is '${PACKAGE_VERSION_COMPATIBLE}', expected ${expected}")
  endif()
endfunction()
string(REPLACE "." ";" _version_parts "${RMDP_VERSION}")
list(GET _version_parts 0 _major)
list(GET _version_parts 1 _minor)
math(EXPR _next_minor "${_minor} + 1")
math(EXPR _next_major "${_major} + 1")
check_version(${_major}.${_minor} TRUE)
check_version(${_major}.${_next_minor} FALSE)
check_version(${_next_major}.0 FALSE)
if(_minor GREATER 0)
  math(EXPR _previous_minor "${_minor} - 1")
  check_version(${_major}.${_previous_minor} FALSE)
endif()

# 3. Configure, build and run the consumer against the prefix only (no package registry, so a
# build tree registered with export(PACKAGE) cannot stand in for the installed package).
set(build_type_args)
if(NOT RMDP_CONFIG STREQUAL "")
  set(build_type_args "-DCMAKE_BUILD_TYPE=${RMDP_CONFIG}")
endif()
run_step("configuring the consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}"
  -G "${CONSUMER_GENERATOR}" "-DCMAKE_CXX_COMPILER=${CONSUMER_CXX_COMPILER}" ${build_type_args}
  "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
file(STRINGS "${consumer_build}/CMakeCache.txt" found_dir REGEX "^rmdp_DIR:")
string(REGEX REPLACE "^rmdp_DIR:[A-Z]*=" "" found_dir "${found_dir}")
get_filename_component(found_dir "${found_dir}" REALPATH)
get_filename_component(expected_dir "${package_dir}" REALPATH)
if(NOT found_dir STREQUAL expected_dir)
  message(FATAL_ERROR "the consumer found rmdp in '${found_dir}', not in the prefix '${expected_dir}'")
endif()

run_step("building the consumer" "${CMAKE_COMMAND}" --build "${consumer_build}" ${config_args})

find_program(consumer_exe consumer PATHS "${consumer_build}" "${consumer_build}/${RMDP_CONFIG}"
  NO_DEFAULT_PATH NO_CACHE)
if(NOT consumer_exe)
  message(FATAL_ERROR "consumer executable not found in ${consumer_build}")
endif()
run_step("running the consumer" "${consumer_exe}")
message(STATUS "consumer output: ${step_output}")

# 4. Its output.
if(NOT step_output MATCHES "^consumer ok states=184 actions=10 ")
  message(FATAL_ERROR "unexpected consumer output:\n${step_output}")
endif()
message(STATUS "package consumer test passed (prefix ${prefix})")
