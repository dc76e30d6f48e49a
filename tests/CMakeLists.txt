find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main shared by every test program (compiled once).
add_library(rmdp_test_main OBJECT catch_main.cpp)
target_link_libraries(rmdp_test_main PUBLIC Catch2::Catch2 rmdp_sanitizers)

# rmdp_add_test(<name> SOURCES ... DEPENDS ...): a Catch2 program whose test cases CTest discovers.
function(rmdp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:rmdp_test_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_DEPENDS} rmdp_warnings rmdp_sanitizers)
  target_compile_definitions(${name} PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A test name that CMake's list syntax splits wrongly (a "[" or ";" in it) would match no test
  # case and pass silently: make that a failure.
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "No test cases matched|No tests ran")
endfunction()

find_package(Threads REQUIRED)
add_subdirectory(confinement)
add_subdirectory(core)
add_subdirectory(learn)
add_subdirectory(eval)
add_subdirectory(dsl)
add_subdirectory(kb)
add_subdirectory(domain)
add_subdirectory(domains)
add_subdirectory(abstraction)
add_subdirectory(transfer)
add_subdirectory(navigation)
add_subdirectory(agents)
add_subdirectory(cli)
add_subdirectory(package)
add_subdirectory(security)
