# example.navigation_claims_domain_not_found: when the study's runs say the experiment file was in
# a folder that does not hold the domain file any more (the study was copied, the checkout moved),
# the claims check must exit with status 1 and ask for --domain, and with --domain it must work.
#   cmake -DPROGRAM=<rmdp_navigation_claims> -DSTUDY=<study folder> -DWORK=<folder>
#     -P check_domain_not_found.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
file(COPY "${STUDY}/study.json" "${STUDY}/runs" DESTINATION "${WORK}/study")
file(GLOB provenances "${WORK}/study/runs/*/provenance.json")
foreach(p IN LISTS provenances)
  file(READ "${p}" text)
  string(JSON text SET "${text}" experiment_file "\"/nonexistent/navigation.toml\"")
  file(WRITE "${p}" "${text}")
endforeach()
execute_process(
  COMMAND "${PROGRAM}" "${WORK}/study" --no-plots -o "${WORK}/claims"
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got ${status}\n${out}\n${err}")
endif()
if(NOT err MATCHES "relative to the experiment file's folder.*/nonexistent.*--domain")
  message(FATAL_ERROR "the message does not ask for --domain:\n${err}")
endif()
execute_process(
  COMMAND "${PROGRAM}" "${WORK}/study" --no-plots -o "${WORK}/claims" --domain "${DOMAIN}"
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "with --domain: exit status ${status}\n${out}\n${err}")
endif()
file(REMOVE_RECURSE "${WORK}")
