# Finding what the Python module needs: a Python 3 interpreter with its development files and
# numpy, and pybind11's CMake package.

# rmdp_find_python(<out>): sets <out> to ON when rmdp is the top-level project, every dependency is
# present and the build is not instrumented (RMDP_SANITIZE, RMDP_BUILD_FUZZERS), else OFF; finds
# quietly, so that a build without them only goes without the module.
function(rmdp_find_python out)
  set(${out} OFF PARENT_SCOPE)
  if(NOT PROJECT_IS_TOP_LEVEL OR RMDP_SANITIZE OR RMDP_BUILD_FUZZERS)
    return()
  endif()
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(NOT Python3_FOUND)
    return()
  endif()
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    return()
  endif()
  _rmdp_python_imports(numpy has_numpy)
  if(has_numpy)
    set(${out} ON PARENT_SCOPE)
  endif()
endfunction()

# _rmdp_python_imports(<module> <out>): whether the found interpreter can import <module>.
function(_rmdp_python_imports module out)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import ${module}"
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()

# rmdp_require_python(): fails configuring, naming what is missing, when RMDP_PYTHON is on without
# its dependencies; sets RMDP_PYTHON_INSTALL_DIR (the prefix's site-packages) and
# RMDP_PYTHON_HAS_PYTEST for the tests.
macro(rmdp_require_python)
  if(RMDP_SANITIZE OR RMDP_BUILD_FUZZERS)
    message(FATAL_ERROR "RMDP_PYTHON cannot be combined with RMDP_SANITIZE or RMDP_BUILD_FUZZERS: "
      "python3 cannot load an instrumented module")
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
  if(NOT Python3_FOUND)
    message(FATAL_ERROR "RMDP_PYTHON needs Python 3 with its development files "
      "(Debian: python3-dev); give the interpreter with -DPython3_EXECUTABLE=...")
  endif()
  find_package(pybind11 2.6 CONFIG)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "RMDP_PYTHON needs pybind11's CMake package (Debian: pybind11-dev)")
  endif()
  _rmdp_python_imports(numpy _rmdp_has_numpy)
  if(NOT _rmdp_has_numpy)
    message(FATAL_ERROR "RMDP_PYTHON: ${Python3_EXECUTABLE} cannot import numpy (Debian: "
      "python3-numpy; where another python3 comes first on PATH, give "
      "-DPython3_EXECUTABLE=/usr/bin/python3)")
  endif()
  _rmdp_python_imports(pytest RMDP_PYTHON_HAS_PYTEST)
  set(RMDP_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python package rmdp, relative to the prefix")
endmacro()
