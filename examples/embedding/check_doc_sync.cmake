# cmake -DDOC=<docs/embedding.md> -DROOT=<source dir> -P check_doc_sync.cmake
#
# Run by the test example.embedding_doc. Every ```cpp block of DOC is a whole example program: it
# follows a marker "<!-- verbatim: PATH -->" (PATH relative to ROOT) and equals that file exactly,
# so that the doc shows what CTest builds and runs, and the docs' checker compiles the same text.
cmake_minimum_required(VERSION 3.25)

foreach(var DOC ROOT)
  if(NOT DEFINED ${var} OR NOT EXISTS "${${var}}")
    message(FATAL_ERROR "check_doc_sync.cmake: ${var} ('${${var}}') does not exist")
  endif()
endforeach()

file(READ "${DOC}" doc)
set(blocks 0)
set(rest "${doc}")
while(TRUE)
  string(FIND "${rest}" "```cpp\n" begin)
  if(begin EQUAL -1)
    break()
  endif()
  math(EXPR blocks "${blocks} + 1")
  string(SUBSTRING "${rest}" 0 ${begin} before)
  string(REGEX MATCH "<!-- verbatim: ([^ ]+) -->\n$" marker "${before}")
  if(NOT marker)
    message(FATAL_ERROR "${DOC}: cpp block ${blocks} does not follow a line "
                        "<!-- verbatim: examples/embedding/FILE.cpp -->")
  endif()
  set(file "${ROOT}/${CMAKE_MATCH_1}")
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "${DOC}: cpp block ${blocks} names ${CMAKE_MATCH_1}, which does not exist")
  endif()
  math(EXPR begin "${begin} + 7")
  string(SUBSTRING "${rest}" ${begin} -1 rest)
  string(FIND "${rest}" "\n```" end)
  if(end EQUAL -1)
    message(FATAL_ERROR "${DOC}: cpp block ${blocks} is not closed")
  endif()
  string(SUBSTRING "${rest}" 0 ${end} block)
  string(SUBSTRING "${rest}" ${end} -1 rest)
  file(READ "${file}" source)
  if(NOT "${block}\n" STREQUAL "${source}")
    message(FATAL_ERROR "${DOC}: cpp block ${blocks} is not ${CMAKE_MATCH_1} as it is; copy the "
                        "whole file into the block again")
  endif()
endwhile()

if(blocks EQUAL 0)
  message(FATAL_ERROR "${DOC}: no cpp block found")
endif()
message(STATUS "the ${blocks} cpp blocks of ${DOC} are the example files")
