# A separate project that builds rmdp from source as part of itself, with
# add_subdirectory(<rmdp source>), as a user vendoring rmdp would. Built by
# ../run_subproject_test.cmake with RMDP_SOURCE_DIR and no build type.
cmake_minimum_required(VERSION 3.25)
project(rmdp_subproject_consumer LANGUAGES CXX)

add_subdirectory("${RMDP_SOURCE_DIR}" rmdp)

# As a subproject rmdp leaves the including project's choices alone: no build type of its own, no
# tests, examples, benchmarks or install rules.
if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "")
  message(FATAL_ERROR "rmdp set the build type '${CMAKE_BUILD_TYPE}' of the project including it")
endif()
foreach(option RMDP_BUILD_TESTS RMDP_BUILD_EXAMPLES RMDP_BUILD_BENCH RMDP_INSTALL)
  if(${option})
    message(FATAL_ERROR "${option} is ON in a subproject build of rmdp")
  endif()
endforeach()
if(TARGET rmdp_test_main)
  message(FATAL_ERROR "rmdp defined its test targets in a subproject build")
endif()

add_executable(subproject_consumer main.cpp)
target_link_libraries(subproject_consumer PRIVATE rmdp::learn)
# The only install rule of this build: cmake --install must install this program and nothing of
# rmdp.
install(TARGETS subproject_consumer RUNTIME DESTINATION bin)
