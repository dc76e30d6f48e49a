# run_step(<name> <command>...): runs one step of a package test, fails with its output when the
# command fails, and leaves its standard output in `step_output`.
function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# install_rmdp(<prefix>): the step `cmake --install` of the build RMDP_BUILD_DIR into <prefix>,
# of the configuration RMDP_CONFIG when it is set (a multi-configuration generator); leaves
# `config_args` (the --config option, or nothing) for the steps that build after it.
macro(install_rmdp prefix)
  set(config_args)
  if(NOT RMDP_CONFIG STREQUAL "")
    set(config_args --config "${RMDP_CONFIG}")
  endif()
  run_step("cmake --install" "${CMAKE_COMMAND}" --install "${RMDP_BUILD_DIR}" --prefix "${prefix}" ${config_args})
endmacro()

# require_variables(<script> <variable>...): fails, naming the script, when a variable it is given
# with -D is unset or empty.
function(require_variables script)
  foreach(var IN LISTS ARGN)
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
      message(FATAL_ERROR "${script}: ${var} is not set")
    endif()
  endforeach()
endfunction()

# fresh_prefix_folders(): `prefix` (the install), `moved` (where it is moved to, to show that it
# is relocatable) and `elsewhere` (an empty working folder) below WORK_DIR, emptied.
macro(fresh_prefix_folders)
  set(prefix "${WORK_DIR}/prefix")
  set(moved "${WORK_DIR}/moved-prefix")
  set(elsewhere "${WORK_DIR}/elsewhere")
  file(REMOVE_RECURSE "${prefix}" "${moved}" "${elsewhere}")
  file(MAKE_DIRECTORY "${elsewhere}")
endmacro()
