# cmake -P script behind cli.show_abstraction_pictures (see CMakeLists.txt beside it): `rmdp show
# --abstraction -o map.png -o map.svg -o map.pdf` in a fresh folder, the command that draws
# docs/img/navigation-abstraction-goal4.png. With gnuplot, every picture is whole, the PNG wider
# than the map alone (the legend stands right of it) and the SVG names σ1 in the legend; without
# gnuplot the test is skipped (cli.show_no_gnuplot covers the error). Variables (-D...):
#   RMDP, WORK_DIR, DOMAIN, GNUPLOT  the program, the folder (emptied first), the navigation domain,
#                                    the gnuplot found at configure time
cmake_minimum_required(VERSION 3.25)

if(GNUPLOT STREQUAL "" OR GNUPLOT MATCHES "NOTFOUND$")
  message(STATUS "gnuplot is not installed: the pictures are not tested")
  return()
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(args show "${DOMAIN}" --task goal=4 --abstraction -o map.png -o map.svg -o map.pdf)
execute_process(COMMAND "${RMDP}" ${args} WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "rmdp ${args}\n--- exit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}---")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expected exit code 0\n${report}")
endif()
if(NOT out MATCHES "\nwrote map\\.png\nwrote map\\.svg\nwrote map\\.pdf\n$")
  message(FATAL_ERROR "stdout does not name the three pictures\n${report}")
endif()
# PNG: signature, IHDR, then the width: the map's 21 squares of 32 pixels are 672 (0x2a0).
file(READ "${WORK_DIR}/map.png" png LIMIT 24 HEX)
if(NOT png MATCHES "^89504e470d0a1a0a0000000d49484452")
  message(FATAL_ERROR "map.png does not start with a PNG header (${png})")
endif()
string(SUBSTRING "${png}" 32 8 width_hex)
math(EXPR width "0x${width_hex}")
if(width LESS_EQUAL 900)
  message(FATAL_ERROR "map.png is ${width} pixels wide: no room for the legend beside the map")
endif()
file(READ "${WORK_DIR}/map.svg" svg)
if(NOT svg MATCHES "</svg>" OR NOT svg MATCHES "σ1 = inCorridor\\(X\\)")
  message(FATAL_ERROR "map.svg is not whole or has no legend naming σ1")
endif()
file(READ "${WORK_DIR}/map.pdf" pdf LIMIT 5 HEX)
if(NOT pdf STREQUAL "255044462d")  # %PDF-
  message(FATAL_ERROR "map.pdf does not start with %PDF- (${pdf})")
endif()
file(GLOB_RECURSE leftovers "${WORK_DIR}/*.tmp-*")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
