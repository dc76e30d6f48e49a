# example.navigation_claims_missing_runs: the claims check of a study folder with a run missing
# must exit with status 1, say how many runs are missing and how to finish the study, and write
# nothing.
#   cmake -DPROGRAM=<rmdp_navigation_claims> -DSTUDY=<study folder> -DWORK=<folder>
#     -P check_missing_runs.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
file(COPY "${STUDY}/study.json" "${STUDY}/runs" DESTINATION "${WORK}/study")
file(GLOB runs LIST_DIRECTORIES true "${WORK}/study/runs/*")
list(GET runs 0 removed)
file(REMOVE_RECURSE "${removed}")
execute_process(
  COMMAND "${PROGRAM}" "${WORK}/study" --no-plots
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got ${status}\n${out}\n${err}")
endif()
if(NOT err MATCHES "1 runs of the study are missing .*rmdp run")
  message(FATAL_ERROR "the message does not say that a run is missing:\n${err}")
endif()
if(EXISTS "${WORK}/study/claims")
  message(FATAL_ERROR "the check wrote into the study folder")
endif()
file(REMOVE_RECURSE "${WORK}")
