# The `rmdp` command line.

# The parts of the program that need neither the DSL nor Prolog (JSON export, the flag checks), as
# an internal library so that tests/cli can unit-test them and the examples share the flag checks.
# Not installed, not exported.
add_library(rmdp_cli_support STATIC model_json.cpp flag_checks.cpp setting_flags.cpp removed_flags.cpp
  sidecar.cpp)
target_include_directories(rmdp_cli_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rmdp_cli_support PUBLIC rmdp::model nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE tomlplusplus::tomlplusplus rmdp_warnings rmdp_sanitizers)
# The shipped data and their short names, found from the program's own path
# (cmake/RmdpData.cmake).
target_sources(rmdp_cli_support PRIVATE shipped_data.cpp)
set_source_files_properties(shipped_data.cpp PROPERTIES
  COMPILE_DEFINITIONS "RMDP_DATA_FROM_BIN=\"${RMDP_DATA_FROM_BIN}\"")

rmdp_add_executable(rmdp MODULE cli LAYER applications
  SOURCES main.cpp task_options.cpp report_error.cpp check_command.cpp compile_command.cpp abstract_command.cpp
          abstraction_options.cpp learn_command.cpp show_command.cpp report_command.cpp run_command.cpp
          progress_line.cpp translate_command.cpp
  DEPENDS rmdp_cli_support rmdp::domain rmdp::eval rmdp::abstraction rmdp::experiment rmdp::navigation rmdp::transfer CLI11::CLI11 nlohmann_json::nlohmann_json)
if(RMDP_INSTALL)
  install(TARGETS rmdp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# build/<dir>/bin/rmdp, the path the docs use.
set_target_properties(rmdp PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
