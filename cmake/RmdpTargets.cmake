# Project-wide build settings as interface targets (never global flags), linked
# privately so that they do not leak into the exported package.

add_library(rmdp_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false -Wrestrict positives inside libstdc++ for
# `"literal" + std::string` at -O2/-O3 (GCC bug 105651).
target_compile_options(rmdp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${RMDP_WARNINGS_AS_ERRORS}>:-Werror>)
# GCC's sanitizer instrumentation gives false -Wmaybe-uninitialized positives (inside std::regex
# and std::function, GCC's manual warns of it): reported, not errors, in a sanitizer build; the
# plain build keeps them errors.
if(RMDP_SANITIZE AND RMDP_WARNINGS_AS_ERRORS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(rmdp_warnings INTERFACE -Wno-error=maybe-uninitialized)
endif()

add_library(rmdp_sanitizers INTERFACE)
if(RMDP_SANITIZE)
  target_compile_options(rmdp_sanitizers INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(rmdp_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
# Fuzzing builds: coverage instrumentation for libFuzzer in every project target (the fuzz
# programs themselves link -fsanitize=fuzzer, see fuzz/CMakeLists.txt).
if(RMDP_BUILD_FUZZERS)
  target_compile_options(rmdp_sanitizers INTERFACE -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  target_link_options(rmdp_sanitizers INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The layers of the library, lowest first (docs/architecture.md). A module may depend only on
# modules of lower layers, and on the modules of its own layer that it names as PEERS.
set(RMDP_LAYERS base model front_end abstraction learning applications)

# _rmdp_declare_module(<caller> <module> <layer> <peers> <dependency>...): checks the rmdp::
# dependencies of a module against its layer and records the module in the layer table. <peers> is
# a list of same-layer modules, or "*" for all of them; <caller> starts every error message.
function(_rmdp_declare_module caller module layer_name peers)
  list(FIND RMDP_LAYERS "${layer_name}" layer)
  if(layer EQUAL -1)
    message(FATAL_ERROR "${caller}: LAYER must be one of ${RMDP_LAYERS}, got '${layer_name}'")
  endif()
  get_property(known GLOBAL PROPERTY RMDP_LAYER_OF_${module})
  if(NOT "${known}" STREQUAL "")
    message(FATAL_ERROR "${caller}: the module is declared twice")
  endif()
  foreach(dependency IN LISTS ARGN)
    if(NOT dependency MATCHES "^rmdp::(.+)$")
      continue()
    endif()
    set(used "${CMAKE_MATCH_1}")
    get_property(used_layer GLOBAL PROPERTY RMDP_LAYER_OF_${used})
    if("${used_layer}" STREQUAL "")
      message(FATAL_ERROR "${caller}: rmdp::${used} is not declared yet: a module "
        "may use only the modules of lower layers and its peers, declared before it")
    endif()
    list(GET RMDP_LAYERS ${used_layer} used_layer_name)
    if(used_layer GREATER layer)
      message(FATAL_ERROR "${caller}: layer '${layer_name}' may not depend on "
        "rmdp::${used} of the higher layer '${used_layer_name}'")
    endif()
    if(used_layer EQUAL layer AND NOT used IN_LIST peers AND NOT "*" IN_LIST peers)
      message(FATAL_ERROR "${caller}: rmdp::${used} is in the same layer "
        "'${layer_name}'; name it in PEERS to allow that")
    endif()
  endforeach()
  foreach(peer IN LISTS peers)
    if(peer STREQUAL "*")
      continue()
    endif()
    get_property(peer_layer GLOBAL PROPERTY RMDP_LAYER_OF_${peer})
    if(NOT "${peer_layer}" STREQUAL "${layer}")
      message(FATAL_ERROR "${caller}: peer '${peer}' is not a module of layer '${layer_name}'")
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY RMDP_LAYER_OF_${module} ${layer})
  set_property(GLOBAL APPEND PROPERTY RMDP_MODULES "${module}")
  list(JOIN peers "," peer_text)
  set_property(GLOBAL APPEND PROPERTY RMDP_LAYER_TABLE "${module}:${layer_name}:${layer}:${peer_text}")
endfunction()

# rmdp_add_library(<module> LAYER <layer> SOURCES ... [PEERS <module>...] [DEPENDS ...]
#                  [PRIVATE_DEPENDS ...])
# Creates rmdp_<module>, its alias rmdp::<module>, and installs it into the export set. Configuring
# fails when an rmdp:: dependency (public or private) lies in a higher layer, or in the same layer
# without being named in PEERS. The module's layer is recorded for the include check
# (cmake/check_layers.cmake, the test layering.includes).
function(rmdp_add_library module)
  cmake_parse_arguments(ARG "" "LAYER" "SOURCES;PEERS;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  _rmdp_declare_module("rmdp_add_library(${module})" ${module} "${ARG_LAYER}" "${ARG_PEERS}" ${ARG_DEPENDS} ${ARG_PRIVATE_DEPENDS})

  add_library(rmdp_${module} ${ARG_SOURCES})
  add_library(rmdp::${module} ALIAS rmdp_${module})
  set_target_properties(rmdp_${module} PROPERTIES EXPORT_NAME ${module} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(rmdp_${module} PUBLIC cxx_std_20)
  target_include_directories(rmdp_${module} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(rmdp_${module} PUBLIC ${ARG_DEPENDS}
    PRIVATE ${ARG_PRIVATE_DEPENDS} $<BUILD_INTERFACE:rmdp_warnings> $<BUILD_INTERFACE:rmdp_sanitizers>)
  if(RMDP_INSTALL)
    install(TARGETS rmdp_${module} EXPORT rmdpTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# rmdp_write_layer_table(<file>): the declared modules as a CMake list of
# "module:layer-name:layer-index:peer,peer" ("*": every module of the layer), read by the include
# check (cmake/check_layers.cmake).
function(rmdp_write_layer_table file)
  get_property(table GLOBAL PROPERTY RMDP_LAYER_TABLE)
  file(WRITE "${file}" "${table}")
endfunction()

# rmdp_add_executable(<name> [MODULE <folder> LAYER <layer>] SOURCES ... DEPENDS ...): project
# programs get the same flags. A program with a MODULE is the module of that folder of its layer
# (src/<layer folder>/<folder>/): it may use every module of its own and the lower layers, and
# its includes are checked like a library's.
function(rmdp_add_executable name)
  cmake_parse_arguments(ARG "" "MODULE;LAYER" "SOURCES;DEPENDS" ${ARGN})
  if(DEFINED ARG_MODULE)
    _rmdp_declare_module("rmdp_add_executable(${name} MODULE ${ARG_MODULE})" ${ARG_MODULE} "${ARG_LAYER}" "*" ${ARG_DEPENDS})
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} rmdp_warnings rmdp_sanitizers)
endfunction()

# rmdp_add_python_module(<name> MODULE <folder> LAYER <layer> SOURCES ... DEPENDS ...): a Python
# extension module (pybind11) that is the module of that folder of its layer, like a program with
# a MODULE: it may use every module of its own and the lower layers, and its includes are checked.
function(rmdp_add_python_module name)
  cmake_parse_arguments(ARG "" "MODULE;LAYER" "SOURCES;DEPENDS" ${ARGN})
  _rmdp_declare_module("rmdp_add_python_module(${name} MODULE ${ARG_MODULE})" ${ARG_MODULE} "${ARG_LAYER}" "*" ${ARG_DEPENDS})
  pybind11_add_module(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} rmdp_warnings)
endfunction()

# rmdp_declare_module(<module> LAYER <layer> [PEERS <module>...]): a module whose folder is in the
# tree but that this build does not build (an option turned it off): declared all the same, so
# that the include check (layering.includes) knows its folder and checks its includes.
function(rmdp_declare_module module)
  cmake_parse_arguments(ARG "" "LAYER" "PEERS" ${ARGN})
  _rmdp_declare_module("rmdp_declare_module(${module})" ${module} "${ARG_LAYER}" "${ARG_PEERS}")
endfunction()
