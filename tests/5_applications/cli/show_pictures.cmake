# cmake -P script behind the cli.show_pictures and cli.show_no_gnuplot tests (see CMakeLists.txt
# beside it): `rmdp show -o map.png --output map.svg` in a fresh folder. Variables (-D...):
#   RMDP, WORK_DIR, DOMAIN  the program, the folder (emptied first), the navigation domain file
#   GNUPLOT                 the gnuplot found at configure time ("" or *-NOTFOUND when none)
#   MODE                    "pictures": with gnuplot, both files are written whole (PNG signature,
#                           an <svg> element); without it the run fails naming the missing program.
#                           "no_gnuplot": PATH without gnuplot: exit 1, a clear message, no file.
# In every case no temporary file (*.tmp-*) may be left in WORK_DIR.
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(args show "${DOMAIN}" --task goal=4 --optimal -o map.png --output map.svg)
if(MODE STREQUAL "no_gnuplot")
  # rmdp links only shared libraries from standard locations, so an empty PATH hides gnuplot alone.
  set(command "${CMAKE_COMMAND}" -E env "PATH=${WORK_DIR}/empty-path" "${RMDP}" ${args})
else()
  set(command "${RMDP}" ${args})
endif()
execute_process(COMMAND ${command} WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "rmdp ${args} (${MODE})\n--- exit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}---")

set(have_gnuplot TRUE)
if(GNUPLOT STREQUAL "" OR GNUPLOT MATCHES "NOTFOUND$" OR MODE STREQUAL "no_gnuplot")
  set(have_gnuplot FALSE)
endif()

if(have_gnuplot)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "expected exit code 0\n${report}")
  endif()
  if(NOT out MATCHES "\nwrote map\\.png\nwrote map\\.svg\n$")
    message(FATAL_ERROR "stdout does not name both pictures\n${report}")
  endif()
  file(READ "${WORK_DIR}/map.png" signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "map.png does not start with the PNG signature (${signature})\n${report}")
  endif()
  file(SIZE "${WORK_DIR}/map.png" png_size)
  if(png_size LESS 1000)
    message(FATAL_ERROR "map.png has only ${png_size} bytes\n${report}")
  endif()
  file(READ "${WORK_DIR}/map.svg" svg)
  if(NOT svg MATCHES "<svg" OR NOT svg MATCHES "</svg>")
    message(FATAL_ERROR "map.svg is not a whole SVG picture\n${report}")
  endif()
else()
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "expected exit code 1 without gnuplot\n${report}")
  endif()
  if(NOT err MATCHES "^rmdp: error: cannot write \"map\\.png\": the program 'gnuplot' was not found in PATH")
    message(FATAL_ERROR "stderr does not say that gnuplot is missing\n${report}")
  endif()
  if(EXISTS "${WORK_DIR}/map.png" OR EXISTS "${WORK_DIR}/map.svg")
    message(FATAL_ERROR "a picture was written without gnuplot\n${report}")
  endif()
endif()
file(GLOB_RECURSE leftovers "${WORK_DIR}/*.tmp-*")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}\n${report}")
endif()
