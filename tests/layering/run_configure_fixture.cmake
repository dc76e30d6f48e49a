# cmake -P script of the layering.configure.* tests: configures the tiny project FIXTURE (which
# declares libraries with cmake/RmdpTargets.cmake of RMDP_SOURCE_DIR) with -DCASE=<CASE> in a fresh
# WORK_DIR, and requires the configure step to succeed (EXPECT_RESULT 0) or fail (1) with EXPECT
# in its output. With EXPECT_TABLE, the layer table it writes must read exactly so (list
# separators written as commas, which survive the test's command line).
# Any mismatch is a FATAL_ERROR, i.e. a failed test.
cmake_minimum_required(VERSION 3.25)

foreach(var RMDP_SOURCE_DIR FIXTURE WORK_DIR CASE EXPECT_RESULT EXPECT GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_configure_fixture.cmake: ${var} is not set")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${FIXTURE}" -B "${WORK_DIR}" -G "${GENERATOR}"
                        "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DRMDP_SOURCE_DIR=${RMDP_SOURCE_DIR}"
                        "-DCASE=${CASE}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(output "${out}${err}")
string(REGEX REPLACE "[ \t\r\n]+" " " flat "${output}")
message(STATUS "configuring the fixture (CASE=${CASE}) exited with ${rc}:\n${output}")
if(EXPECT_RESULT EQUAL 0 AND NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the fixture failed (${rc}); it should have succeeded")
elseif(NOT EXPECT_RESULT EQUAL 0 AND rc EQUAL 0)
  message(FATAL_ERROR "configuring the fixture succeeded; it should have failed")
endif()
string(FIND "${flat}" "${EXPECT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the configure step did not report: ${EXPECT}")
endif()
if(DEFINED EXPECT_TABLE)
  file(READ "${WORK_DIR}/rmdp-layers.txt" table)
  string(REPLACE ";" "," table "${table}")
  if(NOT table STREQUAL EXPECT_TABLE)
    message(FATAL_ERROR "layer table '${table}', expected '${EXPECT_TABLE}'")
  endif()
endif()
