cmake_minimum_required(VERSION 3.25)
project(rmdp VERSION 0.2.0 DESCRIPTION "Reinforcement learning over relational MDPs with abstraction and transfer" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# A default build type only when rmdp is the top-level project: as a subproject the including
# project decides.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RMDP_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(RMDP_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(RMDP_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(RMDP_INSTALL "Generate the install rules (libraries, headers, the rmdp program, CMake package)"
  ${PROJECT_IS_TOP_LEVEL})
option(RMDP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(RMDP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# ALL builds every Catch2 program; UNSANITIZED only those with checks that cannot run under the
# sanitizers (address-space limits, freed-memory accounting): a plain build beside a sanitizer
# build that runs the rest (scripts/test.sh) compiles each test once instead of twice.
set(RMDP_UNIT_TESTS ALL CACHE STRING "Which Catch2 test programs to build (ALL or UNSANITIZED)")
set_property(CACHE RMDP_UNIT_TESTS PROPERTY STRINGS ALL UNSANITIZED)
if(NOT RMDP_UNIT_TESTS MATCHES "^(ALL|UNSANITIZED)$")
  message(FATAL_ERROR "RMDP_UNIT_TESTS must be ALL or UNSANITIZED, not '${RMDP_UNIT_TESTS}'")
endif()
option(RMDP_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; instruments the libraries)" OFF)
if(RMDP_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RMDP_BUILD_FUZZERS needs clang (libFuzzer), e.g. CXX=clang++-14; this is ${CMAKE_CXX_COMPILER_ID}")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(RmdpTargets)
include(RmdpData)

# Every dependency, found once here (cmake/rmdpConfig.cmake.in repeats the ones the installed
# package needs).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(SWIPL 9 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Experiment files are TOML (Debian's libtomlplusplus-dev); runs are identified by SHA-256 (OpenSSL).
find_package(tomlplusplus 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# libseccomp has no CMake package: pkg-config (Debian's libseccomp-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(RMDP_SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
if(RMDP_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()

# The Python module (src/5_applications/python): pybind11 and a Python 3 whose interpreter imports
# numpy (Debian's pybind11-dev, python3-dev, python3-numpy). On by default when rmdp is the top-level
# project, they are found and the build is not instrumented (a sanitizer build's module could not
# be loaded by a plain python3).
# Where another python3 comes first on PATH (pyenv), give Debian's: -DPython3_EXECUTABLE=/usr/bin/python3.
include(RmdpPython)
rmdp_find_python(_rmdp_python_default)
option(RMDP_PYTHON "Build the Python module rmdp" ${_rmdp_python_default})
if(RMDP_PYTHON)
  rmdp_require_python()
endif()

add_subdirectory(src)

if(RMDP_BUILD_TESTS)
  enable_testing()  # before examples and bench, which register smoke tests
endif()
if(RMDP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RMDP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RMDP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RMDP_BUILD_TESTS OR RMDP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Package: find_package(rmdp CONFIG REQUIRED) after cmake --install.
if(RMDP_INSTALL)
  set(RMDP_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/rmdp")
  install(DIRECTORY include/rmdp DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT rmdpTargets NAMESPACE rmdp:: DESTINATION "${RMDP_CMAKE_INSTALL_DIR}")
  configure_package_config_file(cmake/rmdpConfig.cmake.in "${PROJECT_BINARY_DIR}/rmdpConfig.cmake"
    INSTALL_DESTINATION "${RMDP_CMAKE_INSTALL_DIR}")
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/rmdpConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/rmdpConfig.cmake" "${PROJECT_BINARY_DIR}/rmdpConfigVersion.cmake"
    DESTINATION "${RMDP_CMAKE_INSTALL_DIR}")
  # What the installed programs read (domains, knowledge bases, experiment files) and the
  # documents (cmake/RmdpData.cmake).
  rmdp_install_data()
endif()
