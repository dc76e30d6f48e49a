# cmake -P script of the layering.scanner.* tests: copies the fixture tree FIXTURE to WORK_DIR,
# applies one change (MUTATE_TEXT appended as a line to MUTATE_FILE, which may be new), runs the
# include check (SCANNER, i.e. cmake/check_layers.cmake) on the copy with the fixture's own layer
# table, and requires its exit code to be EXPECT_RESULT and its output to contain EXPECT.
# Any mismatch is a FATAL_ERROR, i.e. a failed test.
cmake_minimum_required(VERSION 3.25)

foreach(var SCANNER FIXTURE WORK_DIR EXPECT_RESULT EXPECT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_scanner_fixture.cmake: ${var} is not set")
  endif()
endforeach()

set(tree "${WORK_DIR}/tree")
file(REMOVE_RECURSE "${tree}")
file(MAKE_DIRECTORY "${WORK_DIR}")
file(COPY "${FIXTURE}/" DESTINATION "${tree}")
if(DEFINED MUTATE_FILE AND NOT MUTATE_FILE STREQUAL "")
  file(APPEND "${tree}/${MUTATE_FILE}" "${MUTATE_TEXT}\n")
endif()

execute_process(COMMAND "${CMAKE_COMMAND}" "-DLAYER_TABLE=${tree}/rmdp-layers.txt" "-DROOT=${tree}"
                        -P "${SCANNER}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(output "${out}${err}")
# CMake wraps long messages at word boundaries when they are not indented: compare on one line.
string(REGEX REPLACE "[ \t\r\n]+" " " flat "${output}")
message(STATUS "the include check exited with ${rc}:\n${output}")
if(NOT rc EQUAL EXPECT_RESULT)
  message(FATAL_ERROR "the include check exited with ${rc}, expected ${EXPECT_RESULT}")
endif()
string(FIND "${flat}" "${EXPECT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the include check did not report: ${EXPECT}")
endif()
