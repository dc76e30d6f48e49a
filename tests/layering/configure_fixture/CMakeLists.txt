# A tiny project that declares libraries with rmdp's CMake helpers, for the layering.configure.*
# tests (run_configure_fixture.cmake): CASE=ok is well layered, every other case adds one
# violation on top of it. Configured only, never built.
cmake_minimum_required(VERSION 3.25)
project(rmdp_layering_fixture LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${RMDP_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(RmdpTargets)

rmdp_add_library(base LAYER base SOURCES empty.cpp)
rmdp_add_library(model LAYER model SOURCES empty.cpp DEPENDS rmdp::base)
rmdp_add_library(dsl LAYER front_end SOURCES empty.cpp DEPENDS rmdp::base)
rmdp_add_library(kb LAYER front_end SOURCES empty.cpp PRIVATE_DEPENDS rmdp::base)
rmdp_add_library(domain LAYER front_end SOURCES empty.cpp PEERS dsl DEPENDS rmdp::model rmdp::dsl)
# A program of a layer may use every module of its own layer.
rmdp_add_executable(tool MODULE tool LAYER front_end SOURCES empty.cpp DEPENDS rmdp::kb rmdp::domain)

if(CASE STREQUAL "upward")
  # The model would reach up into the front end.
  rmdp_add_library(shortcut LAYER model SOURCES empty.cpp DEPENDS rmdp::dsl)
elseif(CASE STREQUAL "peer")
  # kb is in the same layer but not named in PEERS (a private dependency is checked too).
  rmdp_add_library(checker LAYER front_end SOURCES empty.cpp PEERS dsl PRIVATE_DEPENDS rmdp::kb)
elseif(CASE STREQUAL "undeclared")
  # A module of a higher layer is declared later, so using it from below names a module not
  # declared yet.
  rmdp_add_library(lookahead LAYER model SOURCES empty.cpp DEPENDS rmdp::learn)
elseif(NOT CASE STREQUAL "ok")
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()

rmdp_write_layer_table("${PROJECT_BINARY_DIR}/rmdp-layers.txt")
message(STATUS "the layering of the fixture holds")
