# cmake -P script behind cli.compile_progress_on_terminal_* (see CMakeLists.txt beside it): `rmdp
# SUBCOMMAND` of a domain that takes seconds to compile, its stderr a terminal (a pty from
# script(1)), shows the compile progress line; the run is stopped once a whole line is there (script
# may write a line in pieces).
#   RMDP, WORK_DIR, SUBCOMMAND ("check" or "compile")
cmake_minimum_required(VERSION 3.25)
find_program(SH sh REQUIRED)
find_program(SCRIPT script REQUIRED)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
# A 700 x 700 grid (490,000 states), stopped by --max-states at 300,000 in any case.
set(width 700)
set(facts "")
math(EXPR last "${width} - 1")
foreach(i RANGE 1 ${last})
  math(EXPR j "${i} + 1")
  string(APPEND facts " succ(${i}, ${j});")
endforeach()
file(WRITE "${WORK_DIR}/grid.rmdp" "domain grid;
type coord;
constants { 1..${width} : coord; }
fluent x(coord), y(coord);
static succ(coord, coord);
facts {${facts} }
action east { pre {| x(I), succ(I, J) |} outcome 1 { add x(J); del x(I); } }
action north { pre {| y(I), succ(I, J) |} outcome 1 { add y(J); del y(I); } }
goal {| x(${width}), y(${width}) |};
initial { 1: x(1), y(1); }
")
set(output "")
if(SUBCOMMAND STREQUAL "compile")
  set(output "--output model.json")
endif()
execute_process(
  COMMAND "${SH}" -c "\"$0\" -qfec \"'$1' $2 grid.rmdp --max-states 300000 $3\" out.txt >/dev/null 2>&1 &
    pid=$!
    while ! grep -q 'compiling: [0-9]* states found, [0-9]* expanded, [0-9]* transitions, about [0-9]* MiB, [0-9]* s' out.txt 2>/dev/null && kill -0 $pid 2>/dev/null; do
      sleep 0.1
    done
    kill -TERM $pid 2>/dev/null; wait $pid; exit 0" "${SCRIPT}" "${RMDP}" "${SUBCOMMAND}" "${output}"
  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc)
file(READ "${WORK_DIR}/out.txt" out)
if(NOT out MATCHES "\rcompiling: [0-9]+ states found, [0-9]+ expanded, [0-9]+ transitions, about [0-9]+ MiB, [0-9]+ s")
  message(FATAL_ERROR "no compile progress line on the terminal:\n${out}")
endif()
