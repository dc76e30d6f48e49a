# cmake -P script behind the cli.compile_threads_* tests: `rmdp compile` the input (with ARGS, '|'
# separated, e.g. a --problem) on 1, 2 and 3 threads (--compile-threads): the exported models must
# be identical, byte for byte. Variables: RMDP, WORK_DIR, INPUT, ARGS (optional).
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
string(REPLACE "|" ";" extra "${ARGS}")
foreach(threads 1 2 3)
  execute_process(COMMAND "${RMDP}" compile "${INPUT}" ${extra} --compile-threads ${threads}
      -o model${threads}.json
    WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "rmdp compile --compile-threads ${threads}: exit ${rc}\n${out}\n${err}")
  endif()
endforeach()
file(READ "${WORK_DIR}/model1.json" one)
foreach(threads 2 3)
  file(READ "${WORK_DIR}/model${threads}.json" other)
  if(NOT one STREQUAL other)
    message(FATAL_ERROR "the models of ${INPUT} on 1 and ${threads} threads differ")
  endif()
endforeach()
