# The Python package rmdp: the extension module rmdp._rmdp (pybind11) and the package's
# __init__.py. In the build tree both land in <build>/python/rmdp, so that
# PYTHONPATH=<build>/python imports it; cmake --install puts them into the prefix's
# site-packages (RMDP_PYTHON_INSTALL_DIR).

rmdp_add_python_module(_rmdp MODULE python LAYER applications
  SOURCES module.cpp errors.cpp interrupt.cpp task_parameters.cpp spaces.cpp domain.cpp environment.cpp abstraction.cpp
    abstract_environment.cpp evaluation.cpp policy_files.cpp learning.cpp
  DEPENDS rmdp::domain rmdp::abstraction rmdp::learn rmdp::eval rmdp::agents rmdp::transfer
    rmdp::experiment)
set(RMDP_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/rmdp")
set_target_properties(_rmdp PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${RMDP_PYTHON_PACKAGE_DIR}")
configure_file(rmdp/__init__.py "${RMDP_PYTHON_PACKAGE_DIR}/__init__.py" COPYONLY)

if(RMDP_INSTALL)
  install(TARGETS _rmdp LIBRARY DESTINATION "${RMDP_PYTHON_INSTALL_DIR}/rmdp")
  install(FILES rmdp/__init__.py DESTINATION "${RMDP_PYTHON_INSTALL_DIR}/rmdp")
endif()
