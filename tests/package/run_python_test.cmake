# cmake -P script run by the package.python test (see CMakeLists.txt beside it):
#   1. cmake --install <build dir> --prefix <WORK_DIR>/prefix (fresh every run);
#   2. checks that the package rmdp (__init__.py and one extension module) is in
#      <prefix>/<PYTHON_DIR>/rmdp, and that the extension has no RPATH or RUNPATH into the build
#      or source tree;
#   3. moves the prefix elsewhere and, from an empty folder, runs python_consumer/consumer.py with
#      PYTHONPATH=<moved prefix>/<PYTHON_DIR> alone (no user site-packages), on the corridor of the
#      CLI tests and the installed navigation domain;
#   4. checks its output.
# Any failure is a FATAL_ERROR, i.e. a failed test. Everything is written below WORK_DIR (in the
# build folder), never into the source tree.
cmake_minimum_required(VERSION 3.25)

include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")
require_variables(run_python_test.cmake RMDP_BUILD_DIR RMDP_VERSION SOURCE_DIR WORK_DIR PYTHON PYTHON_DIR DATA_DIR)
fresh_prefix_folders()

# 1. Install.
install_rmdp("${prefix}")

# 2. The installed package.
set(package "${prefix}/${PYTHON_DIR}/rmdp")
if(NOT EXISTS "${package}/__init__.py")
  message(FATAL_ERROR "not installed: ${package}/__init__.py")
endif()
file(GLOB extension "${package}/_rmdp*.so" "${package}/_rmdp*.pyd")
list(LENGTH extension n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one extension module _rmdp in ${package}, found: ${extension}")
endif()
# The extension links the rmdp libraries statically: a search path into the build or source tree
# would make it load something that the prefix does not hold.
find_program(readelf NAMES readelf llvm-readelf NO_CACHE)
if(readelf)
  run_step("readelf -d" "${readelf}" -d "${extension}")
  string(REGEX MATCHALL "\\((RPATH|RUNPATH)\\)[^\n]*" search_paths "${step_output}")
  foreach(tree "${RMDP_BUILD_DIR}" "${SOURCE_DIR}")
    get_filename_component(real "${tree}" REALPATH)
    foreach(path IN LISTS search_paths)
      string(FIND "${path}" "${tree}" at)
      string(FIND "${path}" "${real}" real_at)
      if(NOT at EQUAL -1 OR NOT real_at EQUAL -1)
        message(FATAL_ERROR "the installed ${extension} searches the tree ${tree}: ${path}")
      endif()
    endforeach()
  endforeach()
else()
  message(STATUS "readelf not found: the extension's search paths are not checked")
endif()

# 3. The installed package, after the prefix was moved, from a folder with nothing in it, with
# only the moved prefix on the module search path.
file(RENAME "${prefix}" "${moved}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env --unset=PYTHONHOME --unset=PYTHONSTARTUP
    "PYTHONPATH=${moved}/${PYTHON_DIR}" PYTHONNOUSERSITE=1 PYTHONDONTWRITEBYTECODE=1
    "${PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/python_consumer/consumer.py" "${moved}" "${RMDP_VERSION}"
    "${SOURCE_DIR}/tests/5_applications/cli/data/corridor.rmdp"
    "${moved}/${DATA_DIR}/domains/navigation.rmdp"
  WORKING_DIRECTORY "${elsewhere}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the Python consumer failed (${rc}):\n--- stdout\n${out}\n--- stderr\n${err}")
endif()
message(STATUS "python consumer output: ${out}")

# 4. Its output: the corridor's V^pi from c1 (closed form) and the navigation task's size.
set(expected_output
  "^python consumer ok version=${RMDP_VERSION} corridor=0\\.627602617[0-9]* navigation_states=184 ")
if(NOT out MATCHES "${expected_output}")
  message(FATAL_ERROR "unexpected output of the Python consumer:\n${out}")
endif()
file(GLOB left_behind "${elsewhere}/*")
if(left_behind)
  message(FATAL_ERROR "the Python consumer wrote into its working folder: ${left_behind}")
endif()
message(STATUS "package python test passed (prefix moved to ${moved})")
