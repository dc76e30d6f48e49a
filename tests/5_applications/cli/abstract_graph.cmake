# cmake -P script behind the cli.abstract_graph_* tests (see CMakeLists.txt beside it): the abstract
# transition graph of `rmdp abstract --format dot`, as dot text and rendered by graphviz, in a
# fresh folder. Variables (-D...):
#   RMDP, WORK_DIR, DOMAIN, TASK  the program, the folder (emptied first), a domain and its task
#   DOT                           the dot found at configure time ("" or *-NOTFOUND when none)
#   MODE                          "render": the dot text is valid (dot renders it without a word)
#                                 and -o graph.svg|png|pdf write whole pictures; without dot the
#                                 run fails naming the program. "no_dot": PATH without dot: exit
#                                 1, a message naming dot and the Debian package, no file.
# In every case no temporary file (*.tmp-*) may be left in WORK_DIR.
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(have_dot TRUE)
if(DOT STREQUAL "" OR DOT MATCHES "NOTFOUND$" OR MODE STREQUAL "no_dot")
  set(have_dot FALSE)
endif()

function(run_rmdp out_var)
  set(args abstract "${DOMAIN}" --task "${TASK}" ${ARGN})
  if(MODE STREQUAL "no_dot")
    # rmdp links only shared libraries from standard locations, so an empty PATH hides dot alone.
    set(command "${CMAKE_COMMAND}" -E env "PATH=${WORK_DIR}/empty-path" "${RMDP}" ${args})
  else()
    set(command "${RMDP}" ${args})
  endif()
  execute_process(COMMAND ${command} WORKING_DIRECTORY "${WORK_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_var}_rc "${rc}" PARENT_SCOPE)
  set(${out_var}_err "${err}" PARENT_SCOPE)
  set(${out_var}_report "rmdp ${args} (${MODE})\n--- exit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}---" PARENT_SCOPE)
endfunction()

# The dot text needs no graphviz; with dot it must render without errors or warnings.
run_rmdp(text --format dot -o graph.dot)
if(NOT text_rc EQUAL 0)
  message(FATAL_ERROR "expected exit code 0 for the dot text\n${text_report}")
endif()
file(READ "${WORK_DIR}/graph.dot" dot_text)
if(NOT dot_text MATCHES "^digraph G {\n" OR NOT dot_text MATCHES "label=\"σ1: ")
  message(FATAL_ERROR "graph.dot is not the transition graph with σ numbered from 1\n${dot_text}")
endif()
if(have_dot)
  execute_process(COMMAND "${DOT}" -Tsvg graph.dot -o checked.svg WORKING_DIRECTORY "${WORK_DIR}"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    message(FATAL_ERROR "dot does not take graph.dot without a word (exit ${rc}):\n${err}")
  endif()
endif()

foreach(extension svg png pdf)
  run_rmdp(picture -o graph.${extension})
  set(file "${WORK_DIR}/graph.${extension}")
  if(have_dot)
    if(NOT picture_rc EQUAL 0)
      message(FATAL_ERROR "expected exit code 0\n${picture_report}")
    endif()
    file(READ "${file}" head LIMIT 8 HEX)
    if(extension STREQUAL "png" AND NOT head STREQUAL "89504e470d0a1a0a")
      message(FATAL_ERROR "graph.png does not start with the PNG signature (${head})")
    elseif(extension STREQUAL "pdf" AND NOT head MATCHES "^255044462d")  # %PDF-
      message(FATAL_ERROR "graph.pdf does not start with %PDF- (${head})")
    elseif(extension STREQUAL "svg")
      file(READ "${file}" svg)
      if(NOT svg MATCHES "<svg" OR NOT svg MATCHES "</svg>" OR NOT svg MATCHES "σ1: ")
        message(FATAL_ERROR "graph.svg is not the whole graph\n${svg}")
      endif()
    endif()
  else()
    if(NOT picture_rc EQUAL 1)
      message(FATAL_ERROR "expected exit code 1 without dot\n${picture_report}")
    endif()
    if(NOT picture_err MATCHES "^rmdp: error: cannot render \"graph\\.${extension}\": the program 'dot' was not found in PATH; rendering a graph needs graphviz \\(Debian: apt-get install graphviz\\)\n$")
      message(FATAL_ERROR "stderr does not say that dot is missing\n${picture_report}")
    endif()
    if(EXISTS "${file}")
      message(FATAL_ERROR "a picture was written without dot\n${picture_report}")
    endif()
  endif()
endforeach()
file(GLOB_RECURSE leftovers "${WORK_DIR}/*.tmp-*")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
