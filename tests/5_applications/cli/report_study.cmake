# cmake -P script behind cli.report_study: `rmdp run` on a small study (data/report.toml), then
# `rmdp report` on its folder: the tables' columns and rows, the summary, the figures, a run
# removed (reported as missing), the same report twice (same bytes) and a missing gnuplot.
# Variables: RMDP, WORK_DIR, EXPERIMENT.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run expect_rc)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${WORK_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL ${expect_rc})
    message(FATAL_ERROR "${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected a match of\n  ${regex}\nin\n${text}")
  endif()
endfunction()

function(expect_same a b)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${WORK_DIR}/${a}" "${WORK_DIR}/${b}"
    RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "${a} and ${b} differ")
  endif()
endfunction()

run(0 "${RMDP}" run "${EXPERIMENT}" -o study --no-progress)

# 2 tasks x 2 runs x (2 Sarsa grid points + S2L-RL + reuse) = 16 runs of 30 episodes.
run(0 "${RMDP}" report study)
expect_match("${out}" "^report of study report: 16 runs, [0-9]+ figures\n" "stdout")
if(NOT err STREQUAL "")
  message(FATAL_ERROR "a complete study reports without warnings, got:\n${err}")
endif()
file(STRINGS "${WORK_DIR}/study/report/runs.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 481)
  message(FATAL_ERROR "runs.csv: expected 1 + 16 x 30 lines, got ${n}")
endif()
list(GET rows 0 header)
expect_match("${header}" "^domain,task,task\\.goal,part,algorithm,param\\.epsilon,run,seed,episode,policy,"
  "runs.csv header")
list(GET rows 1 first)
expect_match("${first}" "^keys_doors,0,c14,sarsa,sarsa,0\\.1,0,[0-9]+,0," "runs.csv first row")
file(READ "${WORK_DIR}/study/report/curves.csv" curves)
expect_match("${curves}" "\nkeys_doors,all,,reuse,s2l,,policy_past,10,0,4," "curves.csv")
expect_match("${curves}" "\nkeys_doors,0,c14,sarsa,sarsa,0\\.3,concrete_value,1,9,2," "curves.csv")
file(READ "${WORK_DIR}/study/report/summary.json" summary)
string(JSON finished GET "${summary}" runs finished)
string(JSON missing GET "${summary}" runs missing)
string(JSON matrices LENGTH "${summary}" transfer)
if(NOT finished EQUAL 16 OR NOT missing EQUAL 0 OR NOT matrices EQUAL 1)
  message(FATAL_ERROR "summary.json: ${finished} finished, ${missing} missing, ${matrices} matrices")
endif()
foreach(figure learning_keys_doors_task0 learning_keys_doors_all values_keys_doors_all
               usage_reuse_keys_doors_all transfer_reuse)
  foreach(ext gp svg png)
    if(NOT EXISTS "${WORK_DIR}/study/report/figures/${figure}.${ext}")
      message(FATAL_ERROR "figures/${figure}.${ext} was not drawn")
    endif()
  endforeach()
endforeach()

# The report is a function of the folder: again, into another folder, the same bytes.
run(0 "${RMDP}" report study -o again --no-figures)
foreach(f runs.csv curves.csv summary.json)
  expect_same(study/report/${f} again/${f})
endforeach()

# A run removed: said on stderr and in summary.json, the rest reported.
file(READ "${WORK_DIR}/study/study.json" study)
string(JSON removed GET "${study}" runs 0 id)
file(REMOVE_RECURSE "${WORK_DIR}/study/runs/${removed}")
run(0 "${RMDP}" report study -o partial --no-figures)
expect_match("${err}" "warning: 1 of 16 runs of the study are missing \\(listed in summary\\.json\\); reporting the 15 that are there"
  "stderr")
expect_match("${err}" "runs/${removed}" "stderr")
file(READ "${WORK_DIR}/partial/summary.json" partial)
string(JSON missing_id GET "${partial}" missing 0 id)
if(NOT missing_id STREQUAL removed)
  message(FATAL_ERROR "summary.json lists ${missing_id} as missing, not ${removed}")
endif()

# Without gnuplot: the tables and the summary, then exit 1 naming gnuplot and --no-figures.
run(1 "${RMDP}" report study -o nognuplot --gnuplot rmdp-no-such-gnuplot)
expect_match("${err}" "rmdp: error: gnuplot \\(\"rmdp-no-such-gnuplot\"\\) cannot be run.*--no-figures"
  "stderr")
foreach(f runs.csv curves.csv summary.json)
  if(NOT EXISTS "${WORK_DIR}/nognuplot/${f}")
    message(FATAL_ERROR "${f} was not written without gnuplot")
  endif()
endforeach()
file(GLOB drawn "${WORK_DIR}/nognuplot/figures/*")
if(drawn)
  message(FATAL_ERROR "figures without gnuplot: ${drawn}")
endif()

# The study's folder cannot take the report (here a file in the way; a read-only folder alike):
# the error names the folder and -o (after the warning that no run is there).
file(COPY "${WORK_DIR}/study/study.json" DESTINATION "${WORK_DIR}/blocked")
file(WRITE "${WORK_DIR}/blocked/report" "in the way")
run(1 "${RMDP}" report blocked --no-figures)
expect_match("${err}" "rmdp: error: cannot create the report's folder \"blocked/report\": .*; write it elsewhere with -o DIR\n$"
  "stderr")
file(REMOVE_RECURSE "${WORK_DIR}")
