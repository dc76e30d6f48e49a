# The include check of the layering (docs/architecture.md), run as a script:
#
#   cmake -DLAYER_TABLE=<build>/rmdp-layers.txt -DROOT=<source tree> -P cmake/check_layers.cmake
#
# LAYER_TABLE is the table the configure step writes (rmdp_write_layer_table in RmdpTargets.cmake):
# a CMake list of "module:layer-name:layer-index:peer,peer", where the peer "*" stands for every
# module of the same layer (the rmdp program). The layer of index n and name L has the folder n_L.
#
# Checked, naming file:line for each violation:
#   - every file below ROOT/include/rmdp, ROOT/src and the layer folders of ROOT/tests lies in
#     <layer folder>/<module>/ of a declared module, in the folder of that module's layer;
#   - every #include "rmdp/..." or <rmdp/...> of a file below ROOT/include and ROOT/src names
#     rmdp/<layer folder>/<module>/..., a declared module in the folder of its layer, and that module
#     lies in a lower layer than the including file's module, is that module itself, or is one of the
#     same-layer peers the including module declares.
# CMake reports the failure as exit code 1, so the script is a test by itself.
cmake_minimum_required(VERSION 3.25)

foreach(var LAYER_TABLE ROOT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_layers.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT EXISTS "${LAYER_TABLE}")
  message(FATAL_ERROR "check_layers.cmake: no layer table ${LAYER_TABLE} (configure the build first)")
endif()

# The table, as variables: layer_of_<m>, folder_of_<m>, peers_of_<m>; the layer folders by index.
file(READ "${LAYER_TABLE}" table)
string(STRIP "${table}" table)
set(modules)
set(layer_folders)
foreach(entry IN LISTS table)
  if(NOT entry MATCHES "^([A-Za-z0-9_]+):([A-Za-z0-9_]+):([0-9]+):([A-Za-z0-9_,*]*)$")
    message(FATAL_ERROR "check_layers.cmake: malformed entry '${entry}' in ${LAYER_TABLE}")
  endif()
  set(module "${CMAKE_MATCH_1}")
  set(layer_of_${module} "${CMAKE_MATCH_3}")
  set(layer_name_of_${module} "${CMAKE_MATCH_2}")
  set(folder_of_${module} "${CMAKE_MATCH_3}_${CMAKE_MATCH_2}")
  string(REPLACE "," ";" peers_of_${module} "${CMAKE_MATCH_4}")
  list(APPEND modules "${module}")
  list(APPEND layer_folders "${folder_of_${module}}")
endforeach()
if(NOT modules)
  message(FATAL_ERROR "check_layers.cmake: ${LAYER_TABLE} declares no module")
endif()
list(REMOVE_DUPLICATES layer_folders)

set(violations)
macro(violation where text)
  list(APPEND violations "${where}: ${text}")
endmacro()

# check_placement(<file relative to ROOT> <path below the layer root> <out module>): the module a
# file belongs to by its folder, or "" (with a violation) when the folder is not a module's.
function(check_placement file below out)
  set(module "")
  if(NOT below MATCHES "^([^/]+)/([^/]+)/")
    if(NOT below MATCHES "^([^/]+/)?CMakeLists.txt$")
      list(APPEND violations "${file}: not inside <layer folder>/<module>/")
    endif()
  elseif(NOT DEFINED layer_of_${CMAKE_MATCH_2})
    list(APPEND violations "${file}: '${CMAKE_MATCH_2}' is not a declared module (rmdp_add_library)")
  elseif(NOT CMAKE_MATCH_1 STREQUAL folder_of_${CMAKE_MATCH_2})
    string(CONCAT text "${file}: module ${CMAKE_MATCH_2} is in layer "
         "${layer_name_of_${CMAKE_MATCH_2}}, so its files belong in ${folder_of_${CMAKE_MATCH_2}}/, "
         "not ${CMAKE_MATCH_1}/")
    list(APPEND violations "${text}")
  else()
    set(module "${CMAKE_MATCH_2}")
  endif()
  set(${out} "${module}" PARENT_SCOPE)
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

# check_includes(<file relative to ROOT> <module>): the rmdp includes of one file.
function(check_includes file module)
  file(READ "${ROOT}/${file}" content)
  # One list element per line: neutralise the characters that CMake's list syntax interprets.
  string(REPLACE "\\" "/" content "${content}")
  string(REPLACE ";" "," content "${content}")
  string(REPLACE "[" "(" content "${content}")
  string(REPLACE "]" ")" content "${content}")
  string(REPLACE "\n" ";" lines "${content}")
  set(number 0)
  set(layer "${layer_of_${module}}")
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"](rmdp/[^>\"]*)[>\"]")
      continue()
    endif()
    set(path "${CMAKE_MATCH_1}")
    set(where "${file}:${number}")
    if(NOT path MATCHES "^rmdp/([^/]+)/([^/]+)/")
      list(APPEND violations "${where}: ${path} is not rmdp/<layer folder>/<module>/...")
      continue()
    endif()
    set(folder "${CMAKE_MATCH_1}")
    set(used "${CMAKE_MATCH_2}")
    if(NOT DEFINED layer_of_${used})
      list(APPEND violations "${where}: ${path} names '${used}', which is not a declared module")
      continue()
    endif()
    if(NOT folder STREQUAL folder_of_${used})
      string(CONCAT text "${where}: ${path} puts module ${used} in ${folder}/, but its layer "
           "${layer_name_of_${used}} has the folder ${folder_of_${used}}/")
      list(APPEND violations "${text}")
      continue()
    endif()
    if(used STREQUAL module)
      continue()
    endif()
    set(used_layer "${layer_of_${used}}")
    if(used_layer GREATER layer)
      string(CONCAT text "${where}: ${module} (layer ${layer_name_of_${module}}) includes ${path} "
           "of the higher layer ${layer_name_of_${used}}")
      list(APPEND violations "${text}")
    elseif(used_layer EQUAL layer AND NOT used IN_LIST peers_of_${module}
           AND NOT "*" IN_LIST peers_of_${module})
      string(CONCAT text "${where}: ${module} includes ${path} of ${used}, a module of its own "
           "layer ${layer_name_of_${module}} that it does not declare in PEERS")
      list(APPEND violations "${text}")
    endif()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

set(scanned 0)
foreach(root include/rmdp src tests)
  if(NOT IS_DIRECTORY "${ROOT}/${root}")
    continue()
  endif()
  file(GLOB_RECURSE files RELATIVE "${ROOT}/${root}" "${ROOT}/${root}/*")
  list(SORT files)
  foreach(below IN LISTS files)
    set(file "${root}/${below}")
    # tests/ also holds suites that span modules (tests/domains, tests/support, ...): only its
    # layer folders mirror the modules.
    if(root STREQUAL "tests")
      if(NOT below MATCHES "^([^/]+)/")
        continue()
      endif()
      if(NOT CMAKE_MATCH_1 MATCHES "^[0-9]+_")
        continue()
      endif()
    endif()
    if(below MATCHES "^([^/]+)/" AND NOT CMAKE_MATCH_1 IN_LIST layer_folders)
      violation("${file}" "${CMAKE_MATCH_1}/ is not the folder of a layer (${layer_folders})")
      continue()
    endif()
    check_placement("${file}" "${below}" module)
    if(module STREQUAL "" OR root STREQUAL "tests" OR NOT below MATCHES "\\.(h|hpp|cpp|ipp|inc)$")
      continue()
    endif()
    check_includes("${file}" "${module}")
    math(EXPR scanned "${scanned} + 1")
  endforeach()
endforeach()

if(violations)
  list(LENGTH violations count)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "the layering is broken in ${count} place(s) (docs/architecture.md, \"Layers\"):\n  ${text}")
endif()
if(scanned EQUAL 0)
  message(FATAL_ERROR "check_layers.cmake: no C++ file found below ${ROOT}/include/rmdp or ${ROOT}/src")
endif()
list(LENGTH modules module_count)
message(STATUS "layering holds: ${scanned} files of ${module_count} modules include only lower layers and declared peers")
