# cmake -P script behind the cli.convention_* tests (see CMakeLists.txt beside it). Variables:
#   RMDP, SOURCE_DIR, VERSION  the program, the source tree, the project's version
#   MODE  "bare": `rmdp` alone exits 0 and prints to stdout exactly what `rmdp --help` prints;
#         "version" / "short_version": `rmdp --version` / `rmdp -V` print
#         "rmdp VERSION (git COMMIT)", COMMIT the first 12 digits of the checkout's commit (with
#         "-dirty" when it had changes) or "unknown" outside a git checkout.
cmake_minimum_required(VERSION 3.25)

function(run_rmdp)
  execute_process(COMMAND "${RMDP}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
  set(report "rmdp ${ARGN}\n--- exit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}---" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "bare")
  run_rmdp(--help)
  set(help "${out}")
  run_rmdp()
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    message(FATAL_ERROR "rmdp alone should exit 0 and write nothing to stderr\n${report}")
  endif()
  if(NOT out STREQUAL help)
    message(FATAL_ERROR "rmdp alone does not print what rmdp --help prints:\n${help}\n${report}")
  endif()
  if(NOT out MATCHES "\n  check +[^\n]+\n  compile +")
    message(FATAL_ERROR "the help does not list the commands\n${report}")
  endif()
elseif(MODE STREQUAL "version" OR MODE STREQUAL "short_version")
  if(MODE STREQUAL "version")
    run_rmdp(--version)
  else()
    run_rmdp(-V)
  endif()
  execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD OUTPUT_VARIABLE commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_failed)
  if(git_failed)
    set(expected "unknown")
  else()
    string(SUBSTRING "${commit}" 0 12 expected)
    string(APPEND expected "(-dirty)?")  # the tree may change between the build and the test
  endif()
  string(REPLACE "." "\\." version "${VERSION}")
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^rmdp ${version} \\(git ${expected}\\)\n$")
    message(FATAL_ERROR "expected 'rmdp ${VERSION} (git ${expected})'\n${report}")
  endif()
else()
  message(FATAL_ERROR "convention.cmake: unknown MODE '${MODE}'")
endif()
