# example.navigation_claims_without_gnuplot: the claims check with a gnuplot that does not exist
# must exit with status 1, name gnuplot in its message, and still write the CSVs and the summary.
#   cmake -DPROGRAM=<rmdp_navigation_claims> -DSTUDY=<study folder> -DOUT=<folder>
#     -P check_missing_gnuplot.cmake
file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND "${PROGRAM}" "${STUDY}" -o "${OUT}" --gnuplot rmdp-no-such-gnuplot
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got ${status}\n${out}\n${err}")
endif()
if(NOT err MATCHES "gnuplot \\(\"rmdp-no-such-gnuplot\"\\) cannot be run.*--no-plots")
  message(FATAL_ERROR "the message does not say that gnuplot is missing:\n${err}")
endif()
foreach(file figure1.csv figure3.csv figure4.csv summary.json report.txt)
  if(NOT EXISTS "${OUT}/${file}")
    message(FATAL_ERROR "${file} was not written")
  endif()
endforeach()
file(GLOB figures "${OUT}/*.svg" "${OUT}/*.png" "${OUT}/*.tmp-*")
if(figures)
  message(FATAL_ERROR "figures or temporaries left behind: ${figures}")
endif()
file(REMOVE_RECURSE "${OUT}")
