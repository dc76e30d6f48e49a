# The shipped domains (domains/*.rmdp with kb/*.pl) compiled and checked against C++ references.
rmdp_add_test(test_domains
  SOURCES test_domains.cpp
  DEPENDS rmdp::domain rmdp::eval rmdp::learn)

# The robot-navigation domain (domains/navigation.rmdp, .map, kb/navigation.pl).
rmdp_add_test(test_navigation
  SOURCES test_navigation.cpp test_navigation_learning.cpp
  DEPENDS rmdp::domain rmdp::abstraction rmdp::eval rmdp::navigation rmdp::experiment)

# The PPDDL domains (domains/ppddl/): compiled through the PPDDL front end and compared, state by
# state, with reference models written in the tests; docs/ppddl.md's pddl blocks are their text.
# The sanitized build compares only the smaller problems (compared_in_this_build), so the program is
# built in both.
rmdp_add_test(test_ppddl_domains UNSANITIZED_CHECKS
  SOURCES reference_mdp.cpp reference_compare.cpp test_triangle_tire.cpp test_exploding_blocks.cpp
    test_elevators.cpp test_ppddl_doc.cpp
  DEPENDS rmdp::ppddl rmdp::domain rmdp::eval)

# The rmdp program on the shipped PPDDL domains: check (state counts, V* and MAXPROB of the
# reference models), abstract with verification, and S2L-RL. Run by run_cli.cmake as the cli.*
# tests are (tests/5_applications/cli/run_cli.cmake lists the checks).
set(RMDP_PPDDL "${PROJECT_SOURCE_DIR}/domains/ppddl")
function(rmdp_ppddl_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT" "ARGS;CHECKS" ${ARGN})
  list(JOIN ARG_ARGS "|" joined)
  add_test(NAME ppddl_cli.${name}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/${name}" "-DARGS=${joined}"
      "-DEXPECT_EXIT=${ARG_EXIT}" ${ARG_CHECKS}
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
  set_tests_properties(ppddl_cli.${name} PROPERTIES TIMEOUT 120 LABELS cli)
endfunction()

set(triangle "${RMDP_PPDDL}/triangle_tire/domain.pddl" --problem "${RMDP_PPDDL}/triangle_tire/p01.pddl")
set(elevators "${RMDP_PPDDL}/elevators/domain.pddl" --problem "${RMDP_PPDDL}/elevators/p01.pddl")
set(exploding "${RMDP_PPDDL}/exploding_blocks/p01.pddl")
rmdp_ppddl_cli_test(check_triangle_tire EXIT 0 ARGS check ${triangle} --strict
  CHECKS "-DSTDOUT_0=^domain +triangle_tire " "-DSTDOUT_1=\nreachable states +80\n"
         "-DSTDOUT_2=\ngoal states +30\nterminal states +2\n"
         "-DSTDOUT_3=\nV\\*\\(b0\\) +76\\.8058 " "-DSTDOUT_4=\ngoal probability +1 from b0"
         "-DSTDOUT_5=\nok\n$" "-DSTDERR_NOT_0=.")
# The 2008 competition's layout: domain and problem in one file, no --problem.
rmdp_ppddl_cli_test(check_exploding_blocks EXIT 0 ARGS check ${exploding}
  CHECKS "-DSTDOUT_0=^domain +exploding_blocksworld " "-DSTDOUT_1=\nreachable states +282\n"
         "-DSTDOUT_2=\ngoal states +12\nterminal states +15\n"
         "-DSTDOUT_3=\nV\\*\\(b0\\) +0\\.773781 " "-DSTDOUT_4=\ngoal probability +1 from b0"
         "-DSTDOUT_5=\nok\n$")
rmdp_ppddl_cli_test(check_elevators EXIT 0 ARGS check ${elevators}
  CHECKS "-DSTDOUT_0=\nreachable states +154\n" "-DSTDOUT_1=\ngoal states +4\nterminal states +30\n"
         "-DSTDOUT_2=\nV\\*\\(b0\\) +14\\.941 " "-DSTDOUT_3=\ngoal probability +0\\.888889 from b0"
         "-DSTDOUT_4=\nok\n$")
# A discount of the command line changes V*, not MAXPROB.
rmdp_ppddl_cli_test(check_triangle_tire_discount EXIT 0 ARGS check ${triangle} --discount 0.5
  CHECKS "-DSTDOUT_0=\nV\\*\\(b0\\) +[0-9.]+ \\(value iteration, discount 0\\.5\\)"
         "-DSTDOUT_NOT_0=\nV\\*\\(b0\\) +76\\.8058" "-DSTDOUT_1=\ngoal probability +1 from b0")

# Abstraction and its verification: the injective substitutions partition S on all three.
rmdp_ppddl_cli_test(abstract_triangle_tire EXIT 0 ARGS abstract ${triangle} --verify --substitution injective
  CHECKS "-DSTDOUT_0=\\|S\\| = 80, \\|S_ab\\| = " "-DSTDOUT_1=partition: yes")
rmdp_ppddl_cli_test(abstract_exploding_blocks EXIT 0 ARGS abstract ${exploding} --verify
  CHECKS "-DSTDOUT_0=\\|S\\| = 282, \\|S_ab\\| = 51, \\|A\\| = 18, \\|A_ab\\| = 4" "-DSTDOUT_1=partition: yes")
rmdp_ppddl_cli_test(abstract_elevators EXIT 0 ARGS abstract ${elevators} --verify --substitution injective
  CHECKS "-DSTDOUT_0=\\|S\\| = 154, \\|S_ab\\| = " "-DSTDOUT_1=partition: yes")
# Plain substitutions overlap on the triangle (several variables may take one location): exit 1.
rmdp_ppddl_cli_test(abstract_triangle_tire_plain EXIT 1 ARGS abstract ${triangle} --verify
  CHECKS "-DSTDERR_0=do not partition S")

# S2L-RL learns on them; V* is the reference's.
rmdp_ppddl_cli_test(learn_s2l_triangle_tire EXIT 0
  ARGS learn ${triangle} --algo s2l --episodes 50 --runs 2 --eval-every 10 --no-progress -o out
  CHECKS "-DSTDOUT_0=^s2l: 2 run\\(s\\) x 50 episodes on \\|S\\| = 80, \\|S_ab\\| = "
         "-DSTDOUT_1=\n  V\\* = 76\\.8058, " "-DSTDOUT_2=wrote out/episodes\\.csv and out/summary\\.json"
         "-DFILES=out/episodes.csv|out/summary.json")
rmdp_ppddl_cli_test(learn_s2l_exploding_blocks EXIT 0
  ARGS learn ${exploding} --algo s2l --episodes 30 --runs 1 --eval-every 10 --no-progress -o out
  CHECKS "-DSTDOUT_0=^s2l: 1 run\\(s\\) x 30 episodes on \\|S\\| = 282, " "-DSTDOUT_1=V\\* = 0\\.773781, final"
         "-DFILES=out/episodes.csv|out/summary.json")
rmdp_ppddl_cli_test(learn_s2l_elevators EXIT 0
  ARGS learn ${elevators} --algo s2l --episodes 30 --runs 1 --eval-every 10 --no-progress -o out
  CHECKS "-DSTDOUT_0=^s2l: 1 run\\(s\\) x 30 episodes on \\|S\\| = 154, " "-DSTDOUT_1=\n  V\\* = 14\\.941"
         "-DFILES=out/episodes.csv|out/summary.json")

# rmdp translate on each set: the .rmdp translation compiles to the same exported model, byte for
# byte (tests/5_applications/cli/translate_same_model.cmake).
foreach(case "triangle_tire|${RMDP_PPDDL}/triangle_tire/domain.pddl|--problem|${RMDP_PPDDL}/triangle_tire/p01.pddl"
             "exploding_blocks|${RMDP_PPDDL}/exploding_blocks/p01.pddl"
             "elevators|${RMDP_PPDDL}/elevators/domain.pddl|--problem|${RMDP_PPDDL}/elevators/p01.pddl")
  string(REPLACE "|" ";" fields "${case}")
  list(POP_FRONT fields name input)
  list(JOIN fields "|" joined)
  add_test(NAME ppddl_cli.translate_${name}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/translate_${name}" "-DINPUT=${input}"
      "-DARGS=${joined}" "-DHEADER=^// Translated by `rmdp translate` from "
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/translate_same_model.cmake")
  set_tests_properties(ppddl_cli.translate_${name} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
