# Project-wide build settings as interface targets (never global flags), linked
# privately so that they do not leak into the exported package.

add_library(rmdp_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false -Wrestrict positives inside libstdc++ for
# `"literal" + std::string` at -O2/-O3 (GCC bug 105651).
target_compile_options(rmdp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${RMDP_WARNINGS_AS_ERRORS}>:-Werror>)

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

# rmdp_add_library(<module> SOURCES ... [DEPENDS ...] [PRIVATE_DEPENDS ...])
# Creates rmdp_<module>, its alias rmdp::<module>, and installs it into the export set.
function(rmdp_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(rmdp_${module} ${ARG_SOURCES})
  add_library(rmdp::${module} ALIAS rmdp_${module})
  set_target_properties(rmdp_${module} PROPERTIES EXPORT_NAME ${module} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(rmdp_${module} PUBLIC cxx_std_20)
  target_include_directories(rmdp_${module} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(rmdp_${module} PUBLIC ${ARG_DEPENDS}
    PRIVATE ${ARG_PRIVATE_DEPENDS} $<BUILD_INTERFACE:rmdp_warnings> $<BUILD_INTERFACE:rmdp_sanitizers>)
  install(TARGETS rmdp_${module} EXPORT rmdpTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# rmdp_add_executable(<name> SOURCES ... DEPENDS ...): project programs get the same flags.
function(rmdp_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} rmdp_warnings rmdp_sanitizers)
endfunction()
