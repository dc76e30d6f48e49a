# Package consumer test: installs this build into a prefix inside the build folder, then builds and
# runs a separate project (consumer/) that uses it through find_package(rmdp 0.2 CONFIG REQUIRED).
# Skipped in sanitizer builds (the installed libraries would need the sanitizer runtime).
if(NOT RMDP_SANITIZE)
  add_test(NAME package.consumer
    COMMAND "${CMAKE_COMMAND}"
      "-DRMDP_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DRMDP_CONFIG=$<CONFIG>"
      "-DRMDP_VERSION=${PROJECT_VERSION}"
      "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-test"
      "-DCONSUMER_GENERATOR=${CMAKE_GENERATOR}"
      "-DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake")
  # Judged by the exit code: the script stops with FATAL_ERROR (exit 1) on any failure.
  set_tests_properties(package.consumer PROPERTIES TIMEOUT 600 LABELS package)
endif()

# Subproject test: a separate project (subproject/) builds rmdp from source with add_subdirectory,
# links rmdp::learn, and installs nothing of rmdp. Skipped in sanitizer builds like the test above
# (it is a plain build of its own, whose options are the including project's).
if(NOT RMDP_SANITIZE)
  add_test(NAME package.subproject
    COMMAND "${CMAKE_COMMAND}"
      "-DRMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subproject"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subproject-test"
      "-DCONSUMER_GENERATOR=${CMAKE_GENERATOR}"
      "-DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DCONSUMER_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_subproject_test.cmake")
  set_tests_properties(package.subproject PROPERTIES TIMEOUT 600 LABELS package)
endif()

# Install test: installs this build into a prefix inside the build folder, moves the prefix, and
# runs the installed rmdp (and rmdp_navigation_claims when the examples are built) from an empty
# folder on the shipped data, by installed path and by short name. Skipped in sanitizer builds
# like the tests above.
if(NOT RMDP_SANITIZE AND RMDP_INSTALL)
  set(rmdp_with_claims OFF)
  if(TARGET rmdp_navigation_claims)
    set(rmdp_with_claims ON)
  endif()
  add_test(NAME package.install
    COMMAND "${CMAKE_COMMAND}"
      "-DRMDP_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DRMDP_CONFIG=$<CONFIG>"
      "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test"
      "-DBIN_DIR=${CMAKE_INSTALL_BINDIR}"
      "-DDATA_DIR=${RMDP_DATA_INSTALL_DIR}"
      "-DDOC_DIR=${CMAKE_INSTALL_DOCDIR}"
      "-DWITH_CLAIMS=${rmdp_with_claims}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake")
  set_tests_properties(package.install PROPERTIES TIMEOUT 300 LABELS package)
endif()

# Python package test: installs this build into a prefix inside the build folder, moves the
# prefix, and runs a Python program (python_consumer/) that imports the installed package rmdp with
# nothing of the build tree on its path, compiles tasks and evaluates policies. Only with the Python
# module (which cannot be built with the sanitizers).
if(RMDP_PYTHON AND RMDP_INSTALL)
  add_test(NAME package.python
    COMMAND "${CMAKE_COMMAND}"
      "-DRMDP_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DRMDP_CONFIG=$<CONFIG>"
      "-DRMDP_VERSION=${PROJECT_VERSION}"
      "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python-test"
      "-DPYTHON=${Python3_EXECUTABLE}"
      "-DPYTHON_DIR=${RMDP_PYTHON_INSTALL_DIR}"
      "-DDATA_DIR=${RMDP_DATA_INSTALL_DIR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_python_test.cmake")
  set_tests_properties(package.python PROPERTIES TIMEOUT 300 LABELS package)
endif()

# The release documents (CITATION.cff, CHANGELOG.md, LICENSE) agree with each other and with the
# project's version.
add_test(NAME package.metadata
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DPROJECT_VERSION=${PROJECT_VERSION}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_metadata.cmake")
set_tests_properties(package.metadata PROPERTIES TIMEOUT 60 LABELS package)

# The build tree's rmdp finds the source tree's data the way the installed one finds its own
# (cmake/RmdpData.cmake): a shipped domain by short name from a folder that has no such file.
add_test(NAME package.build_tree_short_name
  COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/build-tree-short-name" "-DARGS=check|keys_doors"
    "-DEXPECT_EXIT=0"
    "-DSTDOUT_0=^domain +keys_doors \\([^\n]*/share/rmdp/domains/keys_doors\\.rmdp\\)\n" "-DSTDOUT_1=\nok\n$"
    -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
set_tests_properties(package.build_tree_short_name PROPERTIES TIMEOUT 60 LABELS package)
