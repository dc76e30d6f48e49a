# cmake -P script run by the package.install test (see CMakeLists.txt beside it):
#   1. cmake --install <build dir> --prefix <WORK_DIR>/prefix (fresh every run);
#   2. checks that every shipped domain, knowledge base, file of the navigation study and document
#      of the source tree was installed;
#   3. moves the prefix elsewhere (an installed prefix is relocatable) and, from an empty folder,
#      runs the installed programs on the shipped data by installed path and by short name:
#      check, compile, abstract --verify, an unknown name, a tiny rmdp run of the navigation study
#      and, when the examples are built, rmdp_navigation_claims on its output;
#   4. checks that the source tree's data folders were left as they were.
# Any failure is a FATAL_ERROR, i.e. a failed test. Everything is written below WORK_DIR (in the
# build folder), never into the source tree.
cmake_minimum_required(VERSION 3.25)

include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")
require_variables(run_install_test.cmake RMDP_BUILD_DIR SOURCE_DIR WORK_DIR BIN_DIR DATA_DIR DOC_DIR)
fresh_prefix_folders()

# The source tree's data files, relative to the source tree; kept to compare at the end.
file(GLOB data_files RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/domains/*.rmdp"
  "${SOURCE_DIR}/domains/*.map" "${SOURCE_DIR}/domains/*.facts" "${SOURCE_DIR}/domains/ppddl/*/*.pddl"
  "${SOURCE_DIR}/kb/*.pl"
  "${SOURCE_DIR}/examples/navigation/*.toml" "${SOURCE_DIR}/examples/navigation/*.gp")
file(GLOB_RECURSE doc_files RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/docs/*")
list(APPEND doc_files README.md LICENSE CITATION.cff CHANGELOG.md)
file(GLOB_RECURSE source_data_before RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/domains/*"
  "${SOURCE_DIR}/kb/*" "${SOURCE_DIR}/examples/navigation/*")

# 1. Install.
install_rmdp("${prefix}")

# 2. What was installed.
set(programs rmdp)
if(WITH_CLAIMS)
  list(APPEND programs rmdp_navigation_claims)
endif()
foreach(program IN LISTS programs)
  if(NOT EXISTS "${prefix}/${BIN_DIR}/${program}")
    message(FATAL_ERROR "not installed: ${prefix}/${BIN_DIR}/${program}")
  endif()
endforeach()
list(LENGTH data_files n)
if(n LESS 10)
  message(FATAL_ERROR "only ${n} data files found in ${SOURCE_DIR}: ${data_files}")
endif()
foreach(f IN LISTS data_files)
  if(NOT EXISTS "${prefix}/${DATA_DIR}/${f}")
    message(FATAL_ERROR "not installed: ${prefix}/${DATA_DIR}/${f}")
  endif()
endforeach()
foreach(f IN LISTS doc_files)
  if(NOT EXISTS "${prefix}/${DOC_DIR}/${f}")
    message(FATAL_ERROR "not installed: ${prefix}/${DOC_DIR}/${f}")
  endif()
endforeach()

# 3. The installed programs, after the prefix was moved, from a folder with nothing in it.
file(RENAME "${prefix}" "${moved}")
set(rmdp "${moved}/${BIN_DIR}/rmdp")
set(data "${moved}/${DATA_DIR}")

# run_installed(<exit code> <program> <arg>...): runs a program in `elsewhere`, fails unless it
# exits with the code; leaves its output in `out` and `err`.
function(run_installed expected)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${elsewhere}" RESULT_VARIABLE rc
    OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc STREQUAL "${expected}")
    message(FATAL_ERROR "exit ${rc}, expected ${expected}:\n${ARGN}\n--- stdout\n${o}\n--- stderr\n${e}")
  endif()
  set(out "${o}" PARENT_SCOPE)
  set(err "${e}" PARENT_SCOPE)
endfunction()

# expect_match(<text> <what> <regex>...): fails unless the text matches every regular expression.
function(expect_match text what)
  foreach(regex IN LISTS ARGN)
    if(NOT text MATCHES "${regex}")
      message(FATAL_ERROR "${what} does not match '${regex}':\n${text}")
    endif()
  endforeach()
endfunction()

string(REGEX REPLACE "([][.+*?()^$|\\])" "\\\\\\1" data_regex "${data}")

# By installed path, and by short name: the same installed file.
run_installed(0 "${rmdp}" check "${data}/domains/navigation.rmdp")
expect_match("${out}" "rmdp check (installed path)"
  "^domain +navigation \\(${data_regex}/domains/navigation\\.rmdp\\)\n" "\nok\n$")
run_installed(0 "${rmdp}" check navigation --task goal=12)
expect_match("${out}" "rmdp check navigation"
  "^domain +navigation \\(${data_regex}/domains/navigation\\.rmdp\\)\n" "goal=12 \\(--task\\)"
  "\nok\n$")
run_installed(0 "${rmdp}" compile keys_doors.rmdp --task goal=c24 -o model.json)
if(NOT EXISTS "${elsewhere}/model.json")
  message(FATAL_ERROR "rmdp compile keys_doors.rmdp wrote no ${elsewhere}/model.json")
endif()
run_installed(0 "${rmdp}" abstract navigation --task goal=4 --verify)
expect_match("${out}" "rmdp abstract navigation --verify" "\npartition: yes\n")

# A name that is neither a file nor a shipped domain: the error lists the shipped names.
set(domain_names "")
foreach(f IN LISTS data_files)
  if(f MATCHES "^domains/(.*)\\.rmdp$")
    list(APPEND domain_names "${CMAKE_MATCH_1}")
  endif()
endforeach()
list(SORT domain_names)
list(JOIN domain_names ", " domain_list)
run_installed(1 "${rmdp}" check navigaton)
expect_match("${err}" "rmdp check navigaton"
  "^rmdp: error: FILE \"navigaton\": no such file .*, nor a domain shipped with rmdp \\(${domain_list}\\)\n$")

# The navigation study by its short name, tiny: 2 tasks, 1 run, 5 episodes.
run_installed(0 "${rmdp}" run navigation --set experiment.runs=1 --set experiment.episodes=5
  "--set" "domain.0.tasks={goal=[4,12]}")
expect_match("${out}" "rmdp run navigation" "^study navigation in results/navigation, shard 1/1: 10 run")
file(GLOB provenance "${elsewhere}/results/navigation/runs/*/provenance.json")
list(LENGTH provenance n)
if(NOT n EQUAL 10)
  message(FATAL_ERROR "expected 10 runs in ${elsewhere}/results/navigation/runs, found ${n}")
endif()
list(GET provenance 0 first)
file(READ "${first}" record)
string(JSON experiment_file GET "${record}" experiment_file)
if(NOT experiment_file STREQUAL "${data}/examples/navigation/navigation.toml")
  message(FATAL_ERROR "the runs were read from ${experiment_file}, not from the installed study")
endif()

# The claims check finds the installed gnuplot scripts and, through the runs' provenance, the
# installed domain.
if(WITH_CLAIMS)
  set(claims "${moved}/${BIN_DIR}/rmdp_navigation_claims")
  run_installed(0 "${claims}" --help)
  expect_match("${out}" "rmdp_navigation_claims --help"
    "--plot-scripts TEXT=${data_regex}/examples/navigation\n")
  find_program(gnuplot gnuplot NO_CACHE)
  set(plots "")
  if(NOT gnuplot)
    set(plots --no-plots)
  endif()
  run_installed(0 "${claims}" results/navigation ${plots})
  set(expected claims/figure1.csv claims/summary.json)
  if(gnuplot)
    list(APPEND expected claims/figure1.svg)
  endif()
  foreach(f IN LISTS expected)
    if(NOT EXISTS "${elsewhere}/results/navigation/${f}")
      message(FATAL_ERROR "rmdp_navigation_claims wrote no results/navigation/${f}")
    endif()
  endforeach()
endif()

# 4. The source tree's data folders hold what they held.
file(GLOB_RECURSE source_data_after RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/domains/*"
  "${SOURCE_DIR}/kb/*" "${SOURCE_DIR}/examples/navigation/*")
if(NOT source_data_after STREQUAL source_data_before)
  message(FATAL_ERROR "the source tree's data folders changed:\nbefore: ${source_data_before}\n"
                      "after: ${source_data_after}")
endif()
message(STATUS "package install test passed (prefix moved to ${moved})")
