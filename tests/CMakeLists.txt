include(Catch)

# One Catch2 main shared by every test program (compiled once).
add_library(rmdp_test_main OBJECT catch_main.cpp)
target_link_libraries(rmdp_test_main PUBLIC Catch2::Catch2 rmdp_sanitizers)
# Extra compiler flags of the test programs only, after the build type's (the last -O wins).
set(RMDP_TEST_CXX_FLAGS "" CACHE STRING "Extra compiler flags of the Catch2 test programs")
separate_arguments(_rmdp_test_cxx_flags UNIX_COMMAND "${RMDP_TEST_CXX_FLAGS}")
target_compile_options(rmdp_test_main PRIVATE ${_rmdp_test_cxx_flags})

# rmdp_add_test(<name> [UNSANITIZED_CHECKS] SOURCES ... DEPENDS ...): a Catch2 program whose test
# cases CTest discovers. UNSANITIZED_CHECKS: some of its checks run only without the sanitizers,
# so it is built also when RMDP_UNIT_TESTS is UNSANITIZED. Otherwise the program may not exist:
# settings of it made after this call go inside if(TARGET <name>).
function(rmdp_add_test name)
  cmake_parse_arguments(ARG "UNSANITIZED_CHECKS" "" "SOURCES;DEPENDS" ${ARGN})
  if(RMDP_UNIT_TESTS STREQUAL "UNSANITIZED" AND NOT ARG_UNSANITIZED_CHECKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:rmdp_test_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_DEPENDS} rmdp_warnings rmdp_sanitizers)
  target_compile_definitions(${name} PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${_rmdp_test_cxx_flags})
  # Shared test helpers are included as "support/...".
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  # A test name that CMake's list syntax splits wrongly (a "[" or ";" in it) would match no test
  # case and pass silently: make that a failure.
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "No test cases matched|No tests ran")
endfunction()

# One folder per module, mirroring src/; then the suites that span modules.
add_subdirectory(0_base/base)
add_subdirectory(0_base/confinement)
add_subdirectory(1_model/model)
add_subdirectory(2_front_end/gridworld)
add_subdirectory(2_front_end/dsl)
add_subdirectory(2_front_end/ppddl)
add_subdirectory(2_front_end/kb)
add_subdirectory(2_front_end/domain)
add_subdirectory(3_abstraction/abstraction)
add_subdirectory(4_learning/learn)
add_subdirectory(4_learning/eval)
add_subdirectory(4_learning/agents)
add_subdirectory(5_applications/transfer)
add_subdirectory(5_applications/navigation)
add_subdirectory(5_applications/experiment)
add_subdirectory(5_applications/cli)
add_subdirectory(5_applications/python)
add_subdirectory(domains)
add_subdirectory(layering)
add_subdirectory(schemas)
add_subdirectory(package)
add_subdirectory(security)
add_subdirectory(slurm)
add_subdirectory(docs)

# The mutation list (scripts/mutants.txt) must keep selecting one line per mutant as the code
# changes; otherwise a mutant silently stops testing anything.
add_test(NAME mutants.list COMMAND "${PROJECT_SOURCE_DIR}/scripts/mutants.sh" -n)
set_tests_properties(mutants.list PROPERTIES TIMEOUT 60)
