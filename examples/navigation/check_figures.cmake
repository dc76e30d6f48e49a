# example.navigation_figures: the figures the claims check draws are whole, at the sizes style.gp
# sets, and every key of the scripts is outside the plot.
#   cmake -DPROGRAM=<rmdp_navigation_claims> -DSTUDY=<study folder> -DCLAIMS=<output folder>
#     -DSCRIPTS=<examples/navigation> -P check_figures.cmake
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE "${CLAIMS}")
execute_process(COMMAND "${PROGRAM}" "${STUDY}" -o "${CLAIMS}"
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the claims check failed (exit status ${status})\n${out}\n${err}")
endif()

# Keys: style.gp puts it outside; no figure script may move it back over the curves.
file(GLOB scripts "${SCRIPTS}/style.gp" "${SCRIPTS}/figure*.gp")
set(outside 0)
foreach(script IN LISTS scripts)
  file(STRINGS "${script}" keys REGEX "^[ \t]*set key")
  foreach(key IN LISTS keys)
    if(NOT key MATCHES " outside ")
      message(FATAL_ERROR "${script}: the key is not placed outside the plot: ${key}")
    endif()
    math(EXPR outside "${outside} + 1")
  endforeach()
endforeach()
if(outside EQUAL 0)
  message(FATAL_ERROR "no script in ${SCRIPTS} sets the key outside (gnuplot's default is inside)")
endif()

foreach(figure figure1 figure3_return figure3_cumulative figure4 map_policy_goal4)
  file(READ "${CLAIMS}/${figure}.svg" svg)
  if(NOT svg MATCHES "<svg" OR NOT svg MATCHES "</svg>")
    message(FATAL_ERROR "${figure}.svg is not a whole SVG picture")
  endif()
  file(READ "${CLAIMS}/${figure}.pdf" pdf LIMIT 5 HEX)
  if(NOT pdf STREQUAL "255044462d")  # %PDF-
    message(FATAL_ERROR "${figure}.pdf does not start with %PDF-")
  endif()
  # PNG: the signature, then the IHDR chunk with the width and height (4 bytes each).
  file(READ "${CLAIMS}/${figure}.png" png LIMIT 24 HEX)
  if(NOT png MATCHES "^89504e470d0a1a0a0000000d49484452")
    message(FATAL_ERROR "${figure}.png does not start with a PNG header (${png})")
  endif()
  if(NOT figure MATCHES "^map_")
    string(SUBSTRING "${png}" 32 16 size)
    # 1520 x 880: twice the SVG's 760 x 440.
    if(NOT size STREQUAL "000005f000000370")
      message(FATAL_ERROR "${figure}.png is not 1520 x 880 pixels (IHDR size ${size})")
    endif()
  endif()
endforeach()
file(REMOVE_RECURSE "${CLAIMS}")
