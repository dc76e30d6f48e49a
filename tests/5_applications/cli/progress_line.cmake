# cmake -P script behind cli.progress_interrupted_learn and _run (see CMakeLists.txt beside it):
# `rmdp SUBCOMMAND --progress`, far too long to finish, gets SIGINT once its progress line is on
# stderr; the line must end with a newline, and the exit status must be 130.
#   RMDP, WORK_DIR, SUBCOMMAND ("learn" or "run"), DOMAIN (for learn), EXPERIMENT (for run)
cmake_minimum_required(VERSION 3.25)
find_program(SH sh REQUIRED)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
if(SUBCOMMAND STREQUAL "learn")
  set(args learn "${DOMAIN}" --algo sarsa --episodes 100000000 --progress)
else()
  set(args run "${EXPERIMENT}" -o study --progress --set experiment.episodes=10000000)
endif()
# The signal comes once the line shows (the first update); sh reports a death by SIGINT as 130.
execute_process(
  COMMAND "${SH}" -c "\"$@\" 2>err.txt & pid=$!
    while ! grep -q 'runs' err.txt 2>/dev/null && kill -0 $pid 2>/dev/null; do sleep 0.05; done
    kill -INT $pid; wait $pid" sh "${RMDP}" ${args}
  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
file(READ "${WORK_DIR}/err.txt" err)
set(report "rmdp ${args}\n--- exit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}---")
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "expected exit status 130\n${report}")
endif()
if(NOT err MATCHES "^\rrmdp ${SUBCOMMAND}: runs 0/")
  message(FATAL_ERROR "no progress line\n${report}")
endif()
if(NOT err MATCHES "\n$" OR err MATCHES "[^\n\r]rmdp run: interrupted")
  message(FATAL_ERROR "the progress line does not end with a newline\n${report}")
endif()
