# The Python module's tests: one CTest test per pytest file, run by the interpreter the module was
# built for, with the module imported from the build tree (PYTHONPATH=<build>/python).
if(NOT RMDP_PYTHON)
  return()
endif()
if(NOT RMDP_PYTHON_HAS_PYTEST)
  message(FATAL_ERROR "the Python tests need pytest for ${Python3_EXECUTABLE} (Debian: python3-pytest)")
endif()

file(GLOB _rmdp_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(file IN LISTS _rmdp_python_tests)
  get_filename_component(stem "${file}" NAME_WE)
  string(REGEX REPLACE "^test_" "" name "${stem}")
  add_test(NAME python.${name}
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}")
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR};RMDP_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
