# Tests of the `rmdp` program. Included from tests/CMakeLists.txt with add_subdirectory(cli).

# Unit tests of the parts of the program that need no domain library: JSON export, atomic writes.
rmdp_add_test(test_cli
  SOURCES test_model_json.cpp test_flag_checks.cpp test_setting_flags.cpp test_shipped_data.cpp
          test_sidecar.cpp
  DEPENDS rmdp_cli_support nlohmann_json::nlohmann_json)

# End-to-end tests: run_cli.cmake runs the program once in a fresh folder and checks exit code,
# output and files. rmdp_cli_test(<name> EXIT <code> ARGS <arg>... [CHECKS <-Dvar=value>...])
set(RMDP_CLI_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")
function(rmdp_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT" "ARGS;CHECKS" ${ARGN})
  list(JOIN ARG_ARGS "|" joined)
  add_test(NAME cli.${name}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/${name}"
      "-DARGS=${joined}" "-DEXPECT_EXIT=${ARG_EXIT}" ${ARG_CHECKS}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake")
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 120 LABELS cli)
endfunction()

# --help and --version.
rmdp_cli_test(help EXIT 0 ARGS --help
  CHECKS "-DSTDOUT_0=Usage: rmdp" "-DSTDOUT_1=\n  check +Load" "-DSTDOUT_2=\n  compile +Compile")
rmdp_cli_test(check_help EXIT 0 ARGS check --help
  CHECKS "-DSTDOUT_0=Usage: rmdp check" "-DSTDOUT_1=FILE" "-DSTDOUT_2=--task NAME=VALUE"
         "-DSTDOUT_3=--time-limit SECONDS")
rmdp_cli_test(compile_help EXIT 0 ARGS compile --help
  CHECKS "-DSTDOUT_0=Usage: rmdp compile" "-DSTDOUT_1=-o,--output MODEL.json REQUIRED" "-DSTDOUT_2=--task NAME=VALUE")

# Usage errors exit 2 with CLI11's message.
# Bare, the program prints the general help to stdout.
rmdp_cli_test(no_command EXIT 0 ARGS "" CHECKS "-DSTDOUT_0=^rmdp: reinforcement learning over relational MDPs\nUsage: rmdp " "-DSTDOUT_1=\n  check +Load")
rmdp_cli_test(unknown_command EXIT 2 ARGS frobnicate)
rmdp_cli_test(bad_flag EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --no-such-flag
  CHECKS "-DSTDERR_0=--no-such-flag")
rmdp_cli_test(bad_time_limit EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --time-limit -1
  CHECKS "-DSTDERR_0=--time-limit")
rmdp_cli_test(bad_memory_limit EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --memory-limit 10
  CHECKS "-DSTDERR_0=--memory-limit")
# A library limit reached during the compilation is reported under the flag that sets it.
rmdp_cli_test(max_states_reached EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --max-states 2
  CHECKS "-DSTDERR_0=more than 2 reachable states \\(--max-states\\)" "-DSTDERR_NOT_0=CompileOptions")
rmdp_cli_test(task_without_equals EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --task target
  CHECKS "-DSTDERR_0=--task: target: expected name=value \\(e\\.g\\. --task goal=c81\\)")
rmdp_cli_test(check_without_file EXIT 2 ARGS check CHECKS "-DSTDERR_0=FILE")
# A domain whose goal no episode can reach compiles: a warning, and an error with --strict.
rmdp_cli_test(check_unreachable_goal EXIT 0 ARGS check ${RMDP_CLI_DATA}/unreachable_goal.rmdp
  CHECKS "-DSTDOUT_0=goal reachable     0 of 2 states can reach a goal[^\n]*\nV\\*\\(b0\\) +0 [^\n]*\ngoal probability +0 from b0 .*\nok\n$"
         "-DSTDERR_0=^rmdp: warning: [^\n]*unreachable_goal\\.rmdp: no goal is reachable from the initial state \\(an error with --strict\\)\n$")
rmdp_cli_test(check_unreachable_goal_strict EXIT 1
  ARGS check ${RMDP_CLI_DATA}/unreachable_goal.rmdp --strict
  CHECKS "-DSTDERR_0=^rmdp: error: [^\n]*unreachable_goal\\.rmdp: no goal is reachable from the initial state \\(--strict\\)\n$"
         "-DSTDOUT_NOT_0=\nok\n")
rmdp_cli_test(check_strict_reachable EXIT 0 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --strict
  CHECKS "-DSTDOUT_0=\nok\n$" "-DSTDERR_NOT_0=warning|error")
rmdp_cli_test(compile_without_output EXIT 2 ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp
  CHECKS "-DSTDERR_0=--output is required")

# rmdp check.
rmdp_cli_test(check EXIT 0 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp
  CHECKS "-DSTDOUT_0=^domain +corridor " "-DSTDOUT_1=\ntask parameters +target=c3 \\(default\\)\n"
         "-DSTDOUT_2=\ntypes +1\n" "-DSTDOUT_3=\nconstants +3\n"
         "-DSTDOUT_4=\nstate predicates +1 \\(1 fluent, 0 derived; 1 observed\\)\n"
         "-DSTDOUT_5=\nstatic predicates +1 \\(4 facts\\)\n" "-DSTDOUT_6=\naction predicates +1 \\(1 schema\\)\n"
         "-DSTDOUT_7=\nreachable states +3\nground actions +3\n\\(s,a\\) pairs +3\ntransitions +6\ngoal states +1\n"
         "-DSTDOUT_8=\ngoal reachable +3 of 3 states can reach a goal\nV\\*\\(b0\\) +0\\.627603 \\(value iteration, discount 0\\.9\\)\ngoal probability +1 from b0 \\(MAXPROB: the best policy's, undiscounted\\)\nconstraints +1 constraint, 3 checks \\(states x constraints\\): ok\ntime +[0-9.]+ s"
         "-DSTDOUT_9=\nok\n$" "-DSTDOUT_NOT_0=terminal states")
# A domain with terminal states: their row, the dead ends they are, and V*(b0) and MAXPROB by hand:
# three drives of cost 1 each, the goal (10, on entry) reached after the third with 0.8^3.
rmdp_cli_test(check_terminal EXIT 0 ARGS check ${RMDP_CLI_DATA}/fuel.rmdp
  CHECKS "-DSTDOUT_0=\ngoal states +1\nterminal states +3\ngoal reachable +4 of 10 states can reach a goal; dead ends: 6 states"
         "-DSTDOUT_1=\nV\\*\\(b0\\) +1\\.7683 \\(value iteration, discount 0\\.95\\)\ngoal probability +0\\.512 from b0 "
         "-DSTDOUT_2=\nok\n$")
rmdp_cli_test(check_task EXIT 0
  ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --task target=c1 --task target=c2 --time-limit 2.5
  CHECKS "-DSTDOUT_0=\ntask parameters +target=c2 \\(--task\\)\n" "-DSTDOUT_1=\nreachable states +2\n"
         "-DSTDOUT_2=\ngoal states +1\n")

# Number and count parameters: the task decides the probabilities and the number of cells.
rmdp_cli_test(check_number_and_count_task EXIT 0
  ARGS check ${RMDP_CLI_DATA}/slippery.rmdp --task slip=0.25 --task n=6
  CHECKS "-DSTDOUT_0=\ntask parameters +n=6 \\(--task\\), slip=0\\.25 \\(--task\\), step_cost=-0\\.1 \\(default\\)\n"
         "-DSTDOUT_1=\nconstants +6\n" "-DSTDOUT_2=\nreachable states +6\n")
rmdp_cli_test(task_value_not_a_number EXIT 1 ARGS check ${RMDP_CLI_DATA}/slippery.rmdp --task slip=high
  CHECKS "-DSTDERR_0=^rmdp: error: --task slip=high: 'high' is not a number\n$")
rmdp_cli_test(task_value_not_a_count EXIT 1 ARGS check ${RMDP_CLI_DATA}/slippery.rmdp --task n=2.5
  CHECKS "-DSTDERR_0=^rmdp: error: --task n=2\\.5: '2\\.5' is not a count \\(an integer from 0 to 1000000\\)\n$")
rmdp_cli_test(task_probability_out_of_range EXIT 1 ARGS check ${RMDP_CLI_DATA}/slippery.rmdp --task slip=1.5
  CHECKS "-DSTDERR_0=^rmdp: error: --task slip=1\\.5: outcome probability 1 - slip is -0\\.5, not in \\[0, 1\\] \\(at [^\n]*slippery\\.rmdp:20:11\\)\n$")

# Errors exit 1 with the library's message.
rmdp_cli_test(missing_file EXIT 1 ARGS check no-such-domain.rmdp
  CHECKS "-DSTDERR_0=^rmdp: error: .*no-such-domain\\.rmdp")
rmdp_cli_test(unknown_parameter EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --task no_such_parameter=c1
  CHECKS "-DSTDERR_0=^rmdp: error: --task no_such_parameter=c1: the domain 'corridor' has no task parameter 'no_such_parameter' \\(its parameters: target\\)\n$")
rmdp_cli_test(task_value_not_a_constant EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --task target=zz
  CHECKS "-DSTDERR_0=^rmdp: error: --task target=zz: 'zz' is not a constant of type 'cell'\n$")
rmdp_cli_test(syntax_error EXIT 1 ARGS check ${RMDP_CLI_DATA}/syntax_error.rmdp
  CHECKS "-DSTDERR_0=^[^\n]*syntax_error\\.rmdp:3:[0-9]+: error: expected ")
rmdp_cli_test(unknown_type EXIT 1 ARGS check ${RMDP_CLI_DATA}/unknown_type.rmdp
  CHECKS "-DSTDERR_0=^[^\n]*unknown_type\\.rmdp:[0-9]+:[0-9]+: error: [^\n]*room")

# A PPDDL domain and its problem (--problem), with what PPDDL does not state from the flags or a
# sidecar (flags override it); each of these inputs with a .rmdp file is an error naming its flag.
set(RMDP_TWO_ROUTES "${RMDP_CLI_DATA}/two_routes.pddl")
rmdp_cli_test(ppddl_check EXIT 0 ARGS check ${RMDP_TWO_ROUTES} --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl
  CHECKS "-DSTDOUT_0=^domain +two_routes " "-DSTDOUT_1=\nreachable states +3\n"
         "-DSTDOUT_2=\nV\\*\\(b0\\) +[0-9.]+ \\(value iteration, discount 0\\.95\\)\ngoal probability +1 from b0"
         "-DSTDOUT_3=\nok\n$")
rmdp_cli_test(ppddl_sidecar EXIT 0 ARGS compile ${RMDP_TWO_ROUTES} --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl
  --sidecar ${RMDP_CLI_DATA}/two_routes.toml -o model.json
  CHECKS -DJSON_FILE=model.json -DCONTENT_FILE=model.json "-DCONTENT_0=\"discount\": 0\\.5,"
         "-DCONTENT_1=\"horizon\": 12,")
rmdp_cli_test(ppddl_flags_over_sidecar EXIT 0 ARGS compile ${RMDP_TWO_ROUTES} --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl
  --sidecar ${RMDP_CLI_DATA}/two_routes.toml --discount 0.8 --horizon 30 -o model.json
  CHECKS -DCONTENT_FILE=model.json "-DCONTENT_0=\"discount\": 0\\.8,"
         "-DCONTENT_1=\"horizon\": 30,")
rmdp_cli_test(ppddl_missing_problem EXIT 1 ARGS check ${RMDP_TWO_ROUTES} --problem no-such-problem.pddl
  CHECKS "-DSTDERR_0=^rmdp: error: --problem: cannot read \"no-such-problem\\.pddl\": it does not exist\n$")
set(RMDP_TWO_PROBLEMS "${RMDP_CLI_DATA}/two_routes_problems.pddl")
rmdp_cli_test(ppddl_problem_name EXIT 0 ARGS check ${RMDP_TWO_ROUTES} --problem ${RMDP_TWO_PROBLEMS}
  --problem-name START-AT-B
  CHECKS "-DSTDOUT_0=\nreachable states +2\n" "-DSTDOUT_1=\nok\n$")
rmdp_cli_test(ppddl_problem_name_needed EXIT 1 ARGS check ${RMDP_TWO_ROUTES} --problem ${RMDP_TWO_PROBLEMS}
  CHECKS "-DSTDERR_0=^rmdp: error: --problem-name: must name one of the problems [^\n]*two_routes_problems\\.pddl holds \\(start-at-a, start-at-b\\)\n$")
rmdp_cli_test(ppddl_problem_name_unknown EXIT 1 ARGS check ${RMDP_TWO_ROUTES} --problem ${RMDP_TWO_PROBLEMS}
  --problem-name start-at-c
  CHECKS "-DSTDERR_0=^rmdp: error: --problem-name: 'start-at-c' is no problem of [^\n]*two_routes_problems\\.pddl \\(its problems: start-at-a, start-at-b\\)\n$")
rmdp_cli_test(problem_name_with_rmdp EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --problem-name x
  CHECKS "-DSTDERR_0=^rmdp: error: --problem-name: is only for a PPDDL domain")
rmdp_cli_test(ppddl_bad_sidecar EXIT 1 ARGS check ${RMDP_TWO_ROUTES} --sidecar ${RMDP_CLI_DATA}/bad_sidecar.toml
  CHECKS "-DSTDERR_0=^rmdp: error: --sidecar [^\n]*bad_sidecar\\.toml:2:1: unknown key 'gamma' \\(a sidecar holds discount and horizon\\)\n$")
rmdp_cli_test(ppddl_bad_discount EXIT 2 ARGS check ${RMDP_TWO_ROUTES} --discount 1
  CHECKS "-DSTDERR_0=--discount")
foreach(command "check" "compile|-o|model.json" "abstract" "learn|--algo|sarsa")
  string(REGEX REPLACE "[|].*" "" name "${command}")
  string(REPLACE "|" ";" command "${command}")
  rmdp_cli_test(problem_with_rmdp_${name} EXIT 1
    ARGS ${command} ${RMDP_CLI_DATA}/corridor.rmdp --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl
    CHECKS "-DSTDERR_0=^rmdp: error: --problem: is only for a PPDDL domain \\(\\.pddl, \\.ppddl\\), not [^\n]*corridor\\.rmdp\n$")
endforeach()
rmdp_cli_test(discount_with_rmdp EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --discount 0.5
  CHECKS "-DSTDERR_0=^rmdp: error: --discount: is only for a PPDDL domain \\(\\.pddl, \\.ppddl\\), not [^\n]*corridor\\.rmdp, which states its own discount\n$")
rmdp_cli_test(horizon_with_rmdp EXIT 1 ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp --horizon 5 -o model.json
  CHECKS -DNO_FILE=model.json "-DSTDERR_0=^rmdp: error: --horizon: is only for a PPDDL domain")
rmdp_cli_test(sidecar_with_rmdp EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --sidecar ${RMDP_CLI_DATA}/two_routes.toml
  CHECKS "-DSTDERR_0=^rmdp: error: --sidecar: is only for a PPDDL domain \\(\\.pddl, \\.ppddl\\), not [^\n]*corridor\\.rmdp\n$")

# rmdp translate: the translation compiles to the same model, byte for byte, and translating it
# again changes nothing.
function(rmdp_translate_test name input header)
  list(JOIN ARGN "|" joined)
  add_test(NAME cli.translate_${name}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/translate_${name}"
      "-DINPUT=${input}" "-DARGS=${joined}" "-DHEADER=${header}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/translate_same_model.cmake")
  set_tests_properties(cli.translate_${name} PROPERTIES TIMEOUT 120 LABELS cli)
endfunction()
rmdp_translate_test(ppddl ${RMDP_TWO_ROUTES}
  "^// Translated by `rmdp translate` from .*two_routes\\.pddl and .*two_routes_p1\\.pddl\\.$"
  --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl)
rmdp_translate_test(triangle_tire ${PROJECT_SOURCE_DIR}/domains/ppddl/triangle_tire/domain.pddl
  "^// Translated by `rmdp translate` from .*domain\\.pddl and .*p01\\.pddl\\.$"
  --problem ${PROJECT_SOURCE_DIR}/domains/ppddl/triangle_tire/p01.pddl --horizon 40)
rmdp_translate_test(rmdp_includes ${PROJECT_SOURCE_DIR}/domains/keys_doors.rmdp
  "^// Translated by `rmdp translate` from .*keys_doors\\.rmdp\\.$")
rmdp_translate_test(rmdp_corridor ${RMDP_CLI_DATA}/corridor.rmdp
  "^// Translated by `rmdp translate` from .*corridor\\.rmdp\\.$")
# rmdp compile --compile-threads N: the same model, byte for byte, on 1, 2 and 3 threads; a thread
# count out of range is a bad command line.
function(rmdp_compile_threads_test name input)
  list(JOIN ARGN "|" joined)
  add_test(NAME cli.compile_threads_${name}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/compile_threads_${name}"
      "-DINPUT=${input}" "-DARGS=${joined}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_threads_same_model.cmake")
  set_tests_properties(cli.compile_threads_${name} PROPERTIES TIMEOUT 300 LABELS cli)
endfunction()
foreach(shipped blocksworld keys_doors navigation)
  rmdp_compile_threads_test(${shipped} ${PROJECT_SOURCE_DIR}/domains/${shipped}.rmdp)
endforeach()
rmdp_compile_threads_test(triangle_tire ${PROJECT_SOURCE_DIR}/domains/ppddl/triangle_tire/domain.pddl
  --problem ${PROJECT_SOURCE_DIR}/domains/ppddl/triangle_tire/p02.pddl)
rmdp_compile_threads_test(elevators ${PROJECT_SOURCE_DIR}/domains/ppddl/elevators/domain.pddl
  --problem ${PROJECT_SOURCE_DIR}/domains/ppddl/elevators/p01.pddl)
rmdp_compile_threads_test(exploding_blocks ${PROJECT_SOURCE_DIR}/domains/ppddl/exploding_blocks/p02.pddl)
rmdp_cli_test(bad_compile_threads EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --compile-threads 1025
  CHECKS "-DSTDERR_0=--compile-threads")

rmdp_cli_test(translate_problem_with_rmdp EXIT 1
  ARGS translate ${RMDP_CLI_DATA}/corridor.rmdp --problem ${RMDP_CLI_DATA}/two_routes_p1.pddl -o out.rmdp
  CHECKS -DNO_FILE=out.rmdp "-DSTDERR_0=^rmdp: error: --problem: is only for a PPDDL domain")
rmdp_cli_test(translate_syntax_error EXIT 1
  ARGS translate ${RMDP_CLI_DATA}/syntax_error.rmdp -o out.rmdp
  CHECKS -DNO_FILE=out.rmdp "-DSTDERR_0=^[^\n]*syntax_error\\.rmdp:3:[0-9]+: error: expected ")
rmdp_cli_test(translate_without_output EXIT 2 ARGS translate ${RMDP_CLI_DATA}/corridor.rmdp
  CHECKS "-DSTDERR_0=--output is required")

# rmdp compile -o.
rmdp_cli_test(compile EXIT 0 ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp -o model.json
  CHECKS -DJSON_FILE=model.json -DJSON_STATES=3 -DJSON_ACTIONS=3 -DJSON_PAIRS=3 -DJSON_OUTCOMES=6
         -DJSON_GOALS=1 -DJSON_INITIAL=1 "-DSTDOUT_0=^wrote model\\.json: ")
rmdp_cli_test(compile_task EXIT 0
  ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp --task target=c2 -o model.json
  CHECKS -DJSON_FILE=model.json -DJSON_STATES=2 -DJSON_PAIRS=1 -DJSON_OUTCOMES=2 -DJSON_GOALS=1)
rmdp_cli_test(export_into_missing_directory EXIT 1
  ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp -o no-such-dir/model.json
  CHECKS -DNO_FILE=no-such-dir/model.json
         "-DSTDERR_0=^rmdp: error: --output: cannot write \"no-such-dir/model\\.json\": the folder \"no-such-dir\" does not exist\n$")
rmdp_cli_test(export_onto_directory EXIT 1
  ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp --output existing-dir
  CHECKS -DMKDIR=existing-dir "-DSTDERR_0=^rmdp: error: --output: cannot write \"existing-dir\": it is a folder\n$")
rmdp_cli_test(compile_error_writes_nothing EXIT 1
  ARGS compile ${RMDP_CLI_DATA}/corridor.rmdp --task no_such_parameter=c1 -o model.json
  CHECKS -DNO_FILE=model.json)

# rmdp abstract: on the shipped domains.
set(RMDP_DOMAINS "${PROJECT_SOURCE_DIR}/domains")
rmdp_cli_test(abstract_help EXIT 0 ARGS abstract --help
  CHECKS "-DSTDOUT_0=Usage: rmdp abstract" "-DSTDOUT_1=--semantics" "-DSTDOUT_2=--verify" "-DSTDOUT_3=--format"
         "-DSTDOUT_4=--action-variables")
rmdp_cli_test(abstract_verify EXIT 0 ARGS abstract ${RMDP_DOMAINS}/blocksworld.rmdp --verify
  CHECKS "-DSTDOUT_0=σ1 = " "-DSTDOUT_1=\\|S\\| = 73, \\|S_ab\\| = " "-DSTDOUT_2=partition: yes")
rmdp_cli_test(abstract_injective EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --verify --substitution injective
  CHECKS "-DSTDOUT_0=partition: yes")
rmdp_cli_test(abstract_plain_overlap EXIT 1 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --verify
  CHECKS "-DSTDERR_0=do not partition S")
rmdp_cli_test(abstract_json EXIT 0 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --format json
  CHECKS "-DSTDOUT_0=\"format\": \"rmdp-abstraction\"" "-DSTDOUT_1=\"state_map\""
         "-DSTDOUT_2=\"action_variables\": \"fresh\"")
rmdp_cli_test(abstract_dot EXIT 0 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --format dot
  CHECKS "-DSTDOUT_0=^digraph G" "-DSTDOUT_1=label=\"σ1: ")
rmdp_cli_test(abstract_unknown_type EXIT 1 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --abstract-types nosuch
  CHECKS "-DSTDERR_0=--abstract-types: unknown type 'nosuch'")
rmdp_cli_test(abstract_unknown_predicate EXIT 1 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --leave-out nope
  CHECKS "-DSTDERR_0=--leave-out: unknown predicate 'nope'")
rmdp_cli_test(abstract_bad_semantics EXIT 2 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --semantics foo
  CHECKS "-DSTDERR_0=--semantics")

# rmdp learn.
set(RMDP_KEYS_DOORS "${PROJECT_SOURCE_DIR}/domains/keys_doors.rmdp")
rmdp_cli_test(learn_help EXIT 0 ARGS learn --help
  CHECKS "-DSTDOUT_0=Usage: rmdp learn" "-DSTDOUT_1=--algo" "-DSTDOUT_2=--eval-every" "-DSTDOUT_3=--jobs")
rmdp_cli_test(learn_s2l EXIT 0
  ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --episodes 50 --runs 2 --eval-every 10 -o out
  CHECKS "-DSTDOUT_0=^s2l: 2 run\\(s\\) x 50 episodes on \\|S\\| = 42" "-DSTDOUT_1=policy usage: concrete"
         "-DSTDOUT_2=V\\* = 0\\.3998" "-DSTDOUT_3=wrote out/episodes\\.csv and out/summary\\.json"
         "-DSTDERR_NOT_0=runs")
rmdp_cli_test(learn_without_algo EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} CHECKS "-DSTDERR_0=--algo")
rmdp_cli_test(learn_bad_algo EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} --algo q-learning
  CHECKS "-DSTDERR_0=--algo" "-DSTDERR_1=q-learning")
rmdp_cli_test(learn_bad_epsilon EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --epsilon 1.5
  CHECKS "-DSTDERR_0=--epsilon")
rmdp_cli_test(learn_bad_discount EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --discount 1
  CHECKS "-DSTDERR_0=--discount: expected a number in \\[0, 1\\)")
rmdp_cli_test(learn_zero_episodes EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 0
  CHECKS "-DSTDERR_0=--episodes")
rmdp_cli_test(learn_bad_abstract_type EXIT 1 ARGS learn ${RMDP_KEYS_DOORS} --algo active --abstract-types room
  CHECKS "-DSTDERR_0=--abstract-types: " "-DSTDERR_1=room")
rmdp_cli_test(learn_out_unwritable EXIT 1 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 5 --output /proc/rmdp-no
  CHECKS "-DSTDERR_0=/proc/rmdp-no")
foreach(algo sarsa active passive s2l)
  add_test(NAME cli.learn_jobs_${algo}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/learn_jobs_${algo}"
      "-DDOMAIN=${RMDP_KEYS_DOORS}" "-DALGO=${algo}" -P "${CMAKE_CURRENT_SOURCE_DIR}/learn_jobs.cmake")
  set_tests_properties(cli.learn_jobs_${algo} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()

rmdp_cli_test(abstract_navigation EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --verify
  CHECKS "-DSTDOUT_0=inRoom\\(X\\) ∧ seeDoor\\(Y\\) ∧ appGoal\\(Y\\) ∧ nearGoal" "-DSTDOUT_1=\\|S\\| = 184, " "-DSTDOUT_2=partition: yes")
# The abstract transition graph as dot text and rendered by graphviz (dot: Debian's graphviz).
find_program(RMDP_DOT dot)
foreach(mode render no_dot)
  foreach(domain navigation keys_doors)
    if(domain STREQUAL "navigation")
      set(file "${RMDP_DOMAINS}/navigation.rmdp")
      set(task goal=4)
    else()
      set(file "${RMDP_KEYS_DOORS}")
      set(task goal=c14)
    endif()
    add_test(NAME cli.abstract_graph_${mode}_${domain}
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/abstract_graph_${mode}_${domain}"
        "-DDOMAIN=${file}" "-DTASK=${task}" "-DDOT=${RMDP_DOT}" "-DMODE=${mode}"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/abstract_graph.cmake")
    set_tests_properties(cli.abstract_graph_${mode}_${domain} PROPERTIES TIMEOUT 120 LABELS cli)
  endforeach()
endforeach()
rmdp_cli_test(abstract_picture_of_text EXIT 2
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --format json --output graph.svg
  CHECKS "-DSTDERR_0=^rmdp: error: --format json cannot be drawn: --output graph\\.svg renders the abstract transition graph \\(--format dot\\)\n$")
add_test(NAME cli.learn_first_run
  COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/learn_first_run"
    "-DDOMAIN=${RMDP_KEYS_DOORS}" -P "${CMAKE_CURRENT_SOURCE_DIR}/learn_first_run.cmake")
set_tests_properties(cli.learn_first_run PROPERTIES TIMEOUT 120 LABELS cli)
add_test(NAME cli.learn_reuse
  COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/learn_reuse"
    "-DNAVIGATION=${PROJECT_SOURCE_DIR}/domains/navigation.rmdp" "-DKEYS_DOORS=${RMDP_KEYS_DOORS}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/learn_reuse.cmake")
set_tests_properties(cli.learn_reuse PROPERTIES TIMEOUT 120 LABELS cli)

# Linked abstract actions: pickup(k1) takes the variable of key_here(...) in its sigma, move stays
# fresh (named after sigma's variables); the default stays fresh.
rmdp_cli_test(abstract_linked EXIT 0 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --action-variables linked
  CHECKS "-DSTDOUT_0=\nσ[0-9]+ = at\\(X\\) ∧ key_here\\(Y\\)\n[^\n]*\n  abstract actions: move\\(Z\\) pickup\\(Y\\)\n"
         "-DSTDOUT_1=\naction variables linked: "
         "-DSTDOUT_2=\nsemantics variant, action variables linked\n$")
rmdp_cli_test(abstract_fresh_default EXIT 0 ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp
  CHECKS "-DSTDOUT_0=\nσ[0-9]+ = at\\(X\\) ∧ key_here\\(Y\\)\n[^\n]*\n  abstract actions: move\\(X\\) pickup\\(X\\)\n"
         "-DSTDOUT_1=\nsemantics variant, action variables fresh\n$" "-DSTDOUT_NOT_0=action variables linked")
rmdp_cli_test(abstract_linked_json EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --action-variables linked --format json
  CHECKS "-DSTDOUT_0=\"action_variables\": \"linked\"" "-DSTDOUT_1=\"name\": \"pickup\\(Y\\)\"")
rmdp_cli_test(abstract_linked_dot EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --action-variables linked --format dot
  CHECKS "-DSTDOUT_0=^digraph G" "-DSTDOUT_1=label=\"unlock\\([YZW]\\)\"")
rmdp_cli_test(abstract_bad_action_variables EXIT 2
  ARGS abstract ${RMDP_DOMAINS}/keys_doors.rmdp --action-variables loose
  CHECKS "-DSTDERR_0=--action-variables: loose not in")
rmdp_cli_test(abstract_explore_by EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-by inRoom,inCorridor
  CHECKS "-DSTDOUT_0=mean abstract actions per σ = 6\n")
rmdp_cli_test(abstract_bad_explore_by EXIT 1
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-by inKitchen
  CHECKS "-DSTDERR_0=--explore-by: unknown predicate 'inKitchen'")
rmdp_cli_test(abstract_explore_all EXIT 0
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-all
       --explore-except inRoom:goToMarkerAppGoal,inRoom:goToMarkerAwayGoal
       --explore-except inCorridor:goToEmptyAppGoal --explore-except inCorridor:goToEmptyAwayGoal
  CHECKS "-DSTDOUT_0=mean abstract actions per σ = 8\n")
rmdp_cli_test(abstract_explore_except_not_pair EXIT 2
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-except inRoom
  CHECKS "-DSTDERR_0=--explore-except: must be PREDICATE:ACTION, got 'inRoom'")
rmdp_cli_test(abstract_bad_explore_except EXIT 1
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-except inRoom:goToKitchen
  CHECKS "-DSTDERR_0=--explore-except: unknown action 'goToKitchen'")
rmdp_cli_test(abstract_explore_all_with_explore_by EXIT 1
  ARGS abstract ${RMDP_DOMAINS}/navigation.rmdp --task goal=4 --explore-all --explore-by inRoom
  CHECKS "-DSTDERR_0=--explore-by: has no effect when every abstract action is explored \\(--explore-all\\)")

# rmdp show: the navigation map and policies as text and pictures.
set(RMDP_NAVIGATION "${PROJECT_SOURCE_DIR}/domains/navigation.rmdp")
rmdp_cli_test(show_help EXIT 0 ARGS show --help
  CHECKS "-DSTDOUT_0=Usage: rmdp show" "-DSTDOUT_1=--policy POLICY\\.json" "-DSTDOUT_2=--optimal"
         "-DSTDOUT_3=-o,--output PICTURE" "-DSTDOUT_4=--numbers")
rmdp_cli_test(show_map EXIT 0 ARGS show ${RMDP_NAVIGATION} --task goal=4
  CHECKS "-DSTDOUT_0=^map [^\n]*navigation\\.map, task goal=4 slip=p0 distance=path ties=neither step_cost=h0: 184 cells, goal 4\n#####################\n#AAAG#BBBB#CCCC#DDDD#\n"
         "-DSTDOUT_1=\n#HHH#################\n#####################\n$")
rmdp_cli_test(show_numbers EXIT 0 ARGS show ${RMDP_NAVIGATION} --task goal=12 --numbers
  CHECKS "-DSTDOUT_0=\n ####   1    2    3    4  ####   5    6    7    8  ####   9   10   11   12G ####  13 ")
rmdp_cli_test(show_optimal EXIT 0 ARGS show ${RMDP_NAVIGATION} --task goal=4 --optimal
  CHECKS "-DSTDOUT_0=\n\noptimal policy \\(value iteration\\):\n#####################\n#>>>G#>>vv#>>vv#>>vv#\n"
         "-DSTDOUT_1=\n###\\^####v####v####v##\n")
rmdp_cli_test(show_policy EXIT 0
  ARGS show ${RMDP_NAVIGATION} --policy ${RMDP_CLI_DATA}/navigation-rooms.policy.json
  CHECKS "-DSTDOUT_0=\nabstract policy navigation-rooms\\.policy\\.json \\(goal=4, slip=p0\\), grounded; 3 of 24 abstract states known:\n#####################\n#>>>G#"
         "-DSTDOUT_1=\n#######\\^#####\\^####\\^##\n")
# The map by abstract state: glyphs in the cells, the legend with σ numbered from 1; no colours
# when standard output is not a terminal.
rmdp_cli_test(show_abstraction EXIT 0 ARGS show ${RMDP_NAVIGATION} --task goal=4 --abstraction
  CHECKS "-DSTDOUT_0=\n\nabstract states \\(24 σ; one character per σ\\):\n#####################\n#gggg#gggg#oooo#oooo#\n"
         "-DSTDOUT_1=\n  1  σ1 = inCorridor\\(X\\) ∧ [^\n]*  \\(1 cell\\)\n"
         "-DSTDOUT_2=\n  o  σ24 = inRoom\\(X\\) ∧ seeEmptySpace  \\(72 cells\\)\n$"
         "-DSTDOUT_NOT_0=\\[48")
rmdp_cli_test(show_abstraction_numbers EXIT 0
  ARGS show ${RMDP_NAVIGATION} --task goal=4 --abstraction --numbers
  CHECKS "-DSTDOUT_0=\nabstract states \\(24 σ; σ numbers\\):\n ### ### [^\n]*\n ###  16  16  16  16 ###  16  16  16  16 ###  24  24  24  24 ###")
# On a terminal (script(1) gives rmdp a pseudo-terminal) the cells take their σ's colours, in the
# map and in the legend; NO_COLOR turns them off.
find_program(RMDP_SCRIPT script)
if(RMDP_SCRIPT)
  string(ASCII 27 esc)
  foreach(case colour no_colour)
    set(command "$<TARGET_FILE:rmdp> show ${RMDP_NAVIGATION} --task goal=4 --abstraction")
    # Two variables, not one list: a '[' in a list element hides the ';' after it.
    if(case STREQUAL "colour")
      set(check_map "-DSTDOUT_0=\n#${esc}\\[48[^m]+mgggg${esc}\\[0m#")
      set(check_legend "-DSTDOUT_1=${esc}\\[0m  σ24 = ")
    else()
      set(command "env NO_COLOR=1 ${command}")
      set(check_map "-DSTDOUT_0=\n#gggg#gggg#oooo#oooo#")
      set(check_legend "-DSTDOUT_NOT_0=\\[48")
    endif()
    add_test(NAME cli.show_abstraction_terminal_${case}
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=${RMDP_SCRIPT}"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/show_abstraction_terminal_${case}"
        "-DARGS=-qec|${command}|/dev/null" "-DEXPECT_EXIT=0" "${check_map}" "${check_legend}"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake")
    set_tests_properties(cli.show_abstraction_terminal_${case} PROPERTIES TIMEOUT 120 LABELS cli)
  endforeach()
endif()
rmdp_cli_test(show_policy_of_another_domain EXIT 1
  ARGS show ${RMDP_NAVIGATION} --policy ${RMDP_CLI_DATA}/corridor.policy.json
  CHECKS "-DSTDERR_0=^rmdp: error: policy file \"[^\"]*corridor\\.policy\\.json\": written for domain \"corridor\", the target task is of domain \"navigation\"")
rmdp_cli_test(show_missing_policy EXIT 1 ARGS show ${RMDP_NAVIGATION} --policy no-such.policy.json
  CHECKS "-DSTDERR_0=^rmdp: error: --policy: cannot read \"no-such\\.policy\\.json\": it does not exist\n$")
rmdp_cli_test(show_policy_and_optimal EXIT 2 ARGS show ${RMDP_NAVIGATION} --optimal --policy x.json
  CHECKS "-DSTDERR_0=--policy excludes --optimal")
rmdp_cli_test(show_default_map_missing EXIT 1 ARGS show ${RMDP_CLI_DATA}/corridor.rmdp
  CHECKS "-DSTDERR_0=^rmdp: error: --map: cannot read \"[^\n]*data/corridor\\.map\": it does not exist \\(the default: FILE with the extension \\.map\\)\n$")
rmdp_cli_test(show_not_a_navigation_task EXIT 1
  ARGS show ${RMDP_CLI_DATA}/corridor.rmdp --map ${PROJECT_SOURCE_DIR}/domains/navigation.map
  CHECKS "-DSTDERR_0=^rmdp: error: state 0 is at\\(c1\\), which is not a cell of the map \\(1 \\.\\. 184\\)")
rmdp_cli_test(show_without_file EXIT 2 ARGS show CHECKS "-DSTDERR_0=FILE")
rmdp_cli_test(show_bad_flag EXIT 2 ARGS show ${RMDP_NAVIGATION} --arrows CHECKS "-DSTDERR_0=--arrows")
find_program(RMDP_GNUPLOT gnuplot)
foreach(mode pictures no_gnuplot)
  add_test(NAME cli.show_${mode}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/show_${mode}"
      "-DDOMAIN=${RMDP_NAVIGATION}" "-DGNUPLOT=${RMDP_GNUPLOT}" "-DMODE=${mode}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/show_pictures.cmake")
  set_tests_properties(cli.show_${mode} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
add_test(NAME cli.show_abstraction_pictures
  COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/show_abstraction_pictures"
    "-DDOMAIN=${RMDP_NAVIGATION}" "-DGNUPLOT=${RMDP_GNUPLOT}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/show_abstraction_pictures.cmake")
set_tests_properties(cli.show_abstraction_pictures PROPERTIES TIMEOUT 120 LABELS cli)

# The confined compile's memory budget: a knowledge base that asserts facts without end stops
# with an error naming the file and the limit.
# Under the sanitizers the confined child has no address-space limit (their shadow memory).
if(NOT RMDP_SANITIZE)
  rmdp_cli_test(check_memory_limit EXIT 1
    ARGS check ${RMDP_CLI_DATA}/memory_hog.rmdp --memory-limit 256 --time-limit 60
    CHECKS "-DSTDERR_0=memory_hog.rmdp: error: " "-DSTDERR_1=memory limit of 256 MiB")
endif()
# rmdp run compiles every task of a study in the same confined child, under the same flags.
if(NOT RMDP_SANITIZE)
  rmdp_cli_test(run_memory_limit EXIT 1
    ARGS run ${RMDP_CLI_DATA}/memory_hog.toml -o o --memory-limit 256 --time-limit 60
    CHECKS "-DSTDERR_0=memory_hog.rmdp: error: " "-DSTDERR_1=memory limit of 256 MiB")
endif()
rmdp_cli_test(run_max_states EXIT 1 ARGS run ${RMDP_CLI_DATA}/corridor_study.toml -o o --max-states 2
  CHECKS "-DSTDERR_0=corridor.rmdp:" "-DSTDERR_1=more than 2 reachable states .--max-states.")
rmdp_cli_test(check_max_states EXIT 1 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --max-states 2
  CHECKS "-DSTDERR_0=corridor.rmdp:" "-DSTDERR_1=more than 2 reachable states .--max-states."
         "-DSTDERR_2=bytes so far")
rmdp_cli_test(bad_max_states EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp --max-states 0
  CHECKS "-DSTDERR_0=--max-states: expected a whole number in .1, 1000000000., got 0")
rmdp_cli_test(time_limit_above_a_day EXIT 2 ARGS check ${RMDP_CLI_DATA}/corridor.rmdp
  --time-limit 100000 CHECKS "-DSTDERR_0=--time-limit: expected a number in .0.001, 86400.")


# Outputs: special files are refused, not replaced; bad paths fail before any work; every {run}
# is replaced; stale temporaries of killed runs are removed (docs/security.md, "Outputs").
set(RMDP_CORRIDOR "${RMDP_CLI_DATA}/corridor.rmdp")
rmdp_cli_test(export_onto_fifo EXIT 1 ARGS compile ${RMDP_CORRIDOR} -o model.fifo
  CHECKS -DMKFIFO=model.fifo
         "-DSTDERR_0=^rmdp: error: --output: cannot write \"model\\.fifo\": it is a FIFO, not a regular file\n$")
rmdp_cli_test(export_onto_symlink EXIT 1 ARGS compile ${RMDP_CORRIDOR} --output link.json
  CHECKS -DSYMLINK=link.json=elsewhere.json -DNO_FILE=elsewhere.json
         "-DSTDERR_0=^rmdp: error: --output: cannot write \"link\\.json\": it is a symbolic link")
rmdp_cli_test(export_empty_path EXIT 2 ARGS compile ${RMDP_CORRIDOR} -o <empty>
  CHECKS "-DSTDERR_0=^--output: the path is empty\n")
rmdp_cli_test(export_removes_stale_temporaries EXIT 0 ARGS compile ${RMDP_CORRIDOR} -o model.json
  CHECKS -DTOUCH=model.json.rmdp.tmp-2147483646-0 -DNO_FILE=model.json.rmdp.tmp-2147483646-0 -DFILES=model.json)
rmdp_cli_test(abstract_output_empty_path EXIT 2 ARGS abstract ${RMDP_CORRIDOR} -o <empty>
  CHECKS "-DSTDERR_0=^--output: the path is empty\n")
rmdp_cli_test(abstract_output_fifo EXIT 1 ARGS abstract ${RMDP_CORRIDOR} --output out.fifo
  CHECKS -DMKFIFO=out.fifo "-DSTDERR_0=^rmdp: error: --output: cannot write \"out\\.fifo\": it is a FIFO")
rmdp_cli_test(learn_out_empty_path EXIT 2 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --output <empty>
  CHECKS "-DSTDERR_0=^--output: the path is empty\n")
rmdp_cli_test(learn_out_fifo_summary EXIT 1 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 5 -o o
  CHECKS -DMKDIR=o -DMKFIFO=o/summary.json -DNO_FILE=o/episodes.csv "-DSTDOUT_NOT_0=sarsa:"
         "-DSTDERR_0=^rmdp: error: --output: cannot write \"o/summary\\.json\": it is a FIFO, not a regular file\n$")
# The policy path is checked before learning: no output folder was written and nothing learned.
rmdp_cli_test(learn_bad_policy_path_fails_first EXIT 1
  ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --episodes 20 -o o --save-abstract-policy no-such-dir/p.json
  CHECKS -DNO_FILE=o "-DSTDOUT_NOT_0=s2l:"
         "-DSTDERR_0=^rmdp: error: --save-abstract-policy: cannot write \"no-such-dir/p\\.json\": the folder \"no-such-dir\" does not exist\n$")
rmdp_cli_test(learn_policy_pattern_every_run EXIT 0
  ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --episodes 5 --runs 2 --save-abstract-policy p{run}-of-{run}.json --no-progress
  CHECKS "-DFILES=p0-of-0.json|p1-of-1.json" -DNO_FILE=p0-of-{run}.json "-DSTDOUT_0=wrote abstract policy p1-of-1\\.json")
rmdp_cli_test(learn_policy_in_new_out_folder EXIT 0
  ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --episodes 5 --output new/o --save-abstract-policy new/o/p.json --no-progress
  CHECKS "-DFILES=new/o/p.json|new/o/summary.json")
rmdp_cli_test(learn_out_publishes_both EXIT 0 ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 5 -o o --no-progress
  CHECKS "-DFILES=o/episodes.csv|o/summary.json")

# Inputs that are not regular files are refused instead of read until they end.
rmdp_cli_test(show_map_fifo EXIT 1 ARGS show ${RMDP_NAVIGATION} --map map.fifo
  CHECKS -DMKFIFO=map.fifo "-DSTDERR_0=^rmdp: error: --map: cannot read \"map\\.fifo\": it is a FIFO, not a regular file\n$")
rmdp_cli_test(show_policy_fifo EXIT 1 ARGS show ${RMDP_NAVIGATION} --policy p.fifo
  CHECKS -DMKFIFO=p.fifo "-DSTDERR_0=^rmdp: error: --policy: cannot read \"p\\.fifo\": it is a FIFO, not a regular file\n$")
rmdp_cli_test(show_picture_empty_path EXIT 2 ARGS show ${RMDP_NAVIGATION} -o <empty>
  CHECKS "-DSTDERR_0=^--output: the path is empty\n")
rmdp_cli_test(learn_reuse_fifo EXIT 1 ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --reuse p.fifo
  CHECKS -DMKFIFO=p.fifo "-DSTDERR_0=^rmdp: error: --reuse: cannot read \"p\\.fifo\": it is a FIFO, not a regular file\n$")
# The binder names the abstraction setting that makes a policy file unusable; rmdp names its flag.
rmdp_cli_test(learn_reuse_linked EXIT 1
  ARGS learn ${RMDP_KEYS_DOORS} --algo s2l --episodes 5 --action-variables linked
       --reuse ${RMDP_CLI_DATA}/corridor.policy.json
  CHECKS "-DSTDERR_0=^rmdp: error: policy file \"[^\"]*corridor\\.policy\\.json\": the target task uses linked abstract actions \\(--action-variables linked\\)"
         "-DSTDERR_NOT_0=AbstractionSettings")

# Numeric flags: NaN, infinities, out-of-range values, wrapping seeds and impossible sizes are
# refused at parse time (exit 2) or before any work (exit 1), with short messages.
# CMake's regular expressions have no {n}: 25 digits in a row would be a printed DBL_MAX.
string(REPEAT "[0-9]" 25 digits_25)
function(rmdp_cli_flag_test name expected_exit expected_message)
  rmdp_cli_test(${name} EXIT ${expected_exit} ARGS ${ARGN}
    CHECKS "-DSTDERR_0=${expected_message}" "-DSTDERR_NOT_0=${digits_25}" "-DSTDOUT_NOT_0=.")
endfunction()
rmdp_cli_flag_test(flag_epsilon_nan 2 "^--epsilon: expected a number in \\[0, 1\\], got nan\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --epsilon nan)
rmdp_cli_flag_test(flag_epsilon_huge 2 "^--epsilon: expected a number in \\[0, 1\\], got 1e999\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --epsilon 1e999)
rmdp_cli_flag_test(flag_initial_q_inf 2 "^--initial-q: expected a number in \\[-1e\\+12, 1e\\+12\\], got inf\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --initial-q inf)
rmdp_cli_flag_test(flag_discount_nan 2 "^--discount: expected a number in .0, 1., got nan\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --discount nan)
rmdp_cli_flag_test(flag_tau0_inf 2 "^--tau0: expected a number in \\[0, 1000000\\], got -inf\n"
  learn ${RMDP_KEYS_DOORS} --algo s2l --tau0 -inf)
rmdp_cli_flag_test(flag_delta_tau_nan 2 "^--delta-tau: expected a number in \\[0, 1000000\\], got NaN\n"
  learn ${RMDP_KEYS_DOORS} --algo s2l --delta-tau NaN)
rmdp_cli_flag_test(flag_time_limit_nan 2 "^--time-limit: expected a number in \\[0\\.001, 86400\\], got nan\n"
  check ${RMDP_CORRIDOR} --time-limit nan)
rmdp_cli_flag_test(flag_time_limit_inf 2 "^--time-limit: expected a number in \\[0\\.001, 86400\\], got inf\n"
  check ${RMDP_CORRIDOR} --time-limit inf)
rmdp_cli_flag_test(flag_seed_negative 2 "^--seed: expected a seed, a whole number in \\[0, 2\\^64 - 1\\], got -1\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --seed -1)
rmdp_cli_flag_test(flag_seed_2_64 2 "^--seed: expected a seed, a whole number in \\[0, 2\\^64 - 1\\], got 18446744073709551616\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --seed 18446744073709551616)
rmdp_cli_flag_test(flag_seed_10_23 2 "^--seed: expected a seed, a whole number in \\[0, 2\\^64 - 1\\], got 100000000000000000000000\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --seed 100000000000000000000000)
rmdp_cli_flag_test(flag_episodes_exponent 2 "^--episodes: expected a whole number in \\[1, 2\\^64 - 1\\], got 1e3\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 1e3)
rmdp_cli_flag_test(flag_runs_negative 2 "^--runs: expected a whole number in \\[1, 2\\^64 - 1\\], got -1\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --runs -1)
rmdp_cli_flag_test(flag_jobs_too_many 2 "^--jobs: at most 256 threads, got 100000\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --jobs 100000)
rmdp_cli_flag_test(flag_long_value_cut 2 "^--epsilon: expected a number in \\[0, 1\\], got aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\\.\\.\\.\n"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --epsilon aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa)
rmdp_cli_flag_test(flag_results_too_large 1
  "^rmdp: error: --runs 100000000 x --episodes 1000000000000: the results would take about [0-9.]+ [TPEZY]B \\([0-9]+ bytes per episode\\), more than the memory \\([0-9.]+ [MGT]B\\)\n$"
  learn ${RMDP_KEYS_DOORS} --algo sarsa --runs 100000000 --episodes 1000000000000)
rmdp_cli_test(flag_seed_largest EXIT 0
  ARGS learn ${RMDP_KEYS_DOORS} --algo sarsa --episodes 3 --seed 18446744073709551615 -o o --no-progress
  CHECKS -DCONTENT_FILE=o/summary.json "-DCONTENT_0=\"seed\": \"18446744073709551615\",")

# rmdp run: a small sweep (data/sweep.toml) resumed, sharded, interrupted, and refused where the
# output folder holds another or a changed study.
set(RMDP_SWEEP "${RMDP_CLI_DATA}/sweep.toml")
foreach(mode resume shards signals folders cwd)
  add_test(NAME cli.run_${mode}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/run_${mode}"
      "-DEXPERIMENT=${RMDP_SWEEP}" "-DMODE=${mode}" -P "${CMAKE_CURRENT_SOURCE_DIR}/run_study.cmake")
  set_tests_properties(cli.run_${mode} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
rmdp_cli_test(run_help EXIT 0 ARGS run --help
  CHECKS "-DSTDOUT_0=Usage: rmdp run" "-DSTDOUT_1=--shard I/N " "-DSTDOUT_2=--new-study"
         "-DSTDOUT_3=--set KEY=VALUE " "-DSTDOUT_NOT_0=I/N:" "-DSTDOUT_NOT_1=KEY=VALUE:")
# A stage the study does not have is a flag out of its range, as --shard 4/3 is.
rmdp_cli_test(run_stage_out_of_range EXIT 2 ARGS run ${RMDP_SWEEP} --stage 5 -o o
  CHECKS "-DSTDERR_0=^--stage: must be below the study's number of stages, 2, got 5\n$")
# An error inside one run names the file's key, the part, the task and the run, and no
# internal settings name; the run that finished before it is kept.
rmdp_cli_test(run_error_in_run EXIT 1 ARGS run ${RMDP_CLI_DATA}/run_error.toml -o o --no-progress
  CHECKS "-DSTDERR_0=^rmdp: error: [^\n]*run_error\\.toml: algorithm\\[1\\]\\.explore_by: [^\n]*no_such_predicate[^\n]* \\(part \"act\", task 0 \\(goal=c14\\), run 0\\)\n$"
         "-DSTDERR_NOT_0=AbstractionSettings")
rmdp_cli_test(run_explore_all_with_explore_by EXIT 1
  ARGS run ${RMDP_CLI_DATA}/run_explore_error.toml -o o --no-progress
  CHECKS "-DSTDERR_0=^rmdp: error: [^\n]*run_explore_error\\.toml: algorithm\\[0\\]\\.explore_by: has no effect when every abstract action is explored \\(explore_all\\) \\(part \"act\", task 0 \\(goal=c14\\), run 0\\)\n$"
         "-DSTDERR_NOT_0=AbstractionSettings")
rmdp_cli_test(run_shard_out_of_range EXIT 2 ARGS run ${RMDP_SWEEP} --shard 4/3
  CHECKS "-DSTDERR_0=--shard: expected I/N with 1 <= I <= N, got 4/3" -DNO_FILE=results)
rmdp_cli_test(run_shard_zero EXIT 2 ARGS run ${RMDP_SWEEP} --shard 0/3
  CHECKS "-DSTDERR_0=--shard: expected I/N with 1 <= I <= N, got 0/3")
rmdp_cli_test(run_shard_malformed EXIT 2 ARGS run ${RMDP_SWEEP} --shard 2
  CHECKS "-DSTDERR_0=--shard: expected I/N, shard I of N \\(e\\.g\\. 2/4\\), got 2")
rmdp_cli_test(run_out_read_only EXIT 1 ARGS run ${RMDP_SWEEP} -o /proc/rmdp-study
  CHECKS "-DSTDERR_0=^rmdp: error: [^\n]*/proc/rmdp-study")
rmdp_cli_test(run_missing_experiment EXIT 1 ARGS run no-such.toml
  CHECKS "-DSTDERR_0=no-such\\.toml" -DNO_FILE=results)
rmdp_cli_test(run_bad_set EXIT 2 ARGS run ${RMDP_SWEEP} --set runs
  CHECKS "-DSTDERR_0=--set: expected KEY=VALUE")

# rmdp run --slurm (docs/experiments.md, "SLURM"): job scripts without a scheduler, a missing
# sbatch, and flags that make no sense with it. The sweep has two stages.
rmdp_cli_test(run_slurm_scripts EXIT 0 ARGS run ${RMDP_SWEEP} -o o --slurm --shards 2
  --slurm-option=--partition=debug
  CHECKS "-DSTDOUT_0=wrote [^\n]*/o/slurm/stage0\\.sbatch\n" "-DSTDOUT_1=/o/slurm/stage1\\.sbatch\n"
         "-DFILES=o/study.json|o/slurm/stage0.sbatch|o/slurm/stage1.sbatch" -DNO_FILE=o/slurm/stage2.sbatch
         -DCONTENT_FILE=o/slurm/stage1.sbatch "-DCONTENT_0=\n#SBATCH --array=1-2\n"
         "-DCONTENT_1=\n#SBATCH --partition=debug\n" "-DCONTENT_2=--shard \"\\$\\{SLURM_ARRAY_TASK_ID\\}/2\" --stage 1 --jobs 1 '--time-limit' '5' '--memory-limit' '4096' '--max-states' '1000000'\n")
rmdp_cli_test(run_slurm_no_sbatch EXIT 1 ARGS run ${RMDP_SWEEP} -o o --slurm --submit
  CHECKS "-DSTDERR_0=^rmdp: error: sbatch not found on PATH\n$" "-DFILES=o/slurm/stage1.sbatch")
set_tests_properties(cli.run_slurm_no_sbatch PROPERTIES
  ENVIRONMENT "PATH=${CMAKE_CURRENT_BINARY_DIR}/work/no-programs-here")
rmdp_cli_test(run_slurm_bad_option EXIT 1 ARGS run ${RMDP_SWEEP} -o o --slurm --slurm-option=partition=x
  CHECKS "-DSTDERR_0=^rmdp: error: --slurm-option: must each be one sbatch option starting with '-', got \"partition=x\"\n$")
rmdp_cli_test(run_slurm_shards_zero EXIT 2 ARGS run ${RMDP_SWEEP} --slurm --shards 0
  CHECKS "-DSTDERR_0=--shards" -DNO_FILE=results)
rmdp_cli_test(run_slurm_with_shard EXIT 2 ARGS run ${RMDP_SWEEP} --slurm --shard 1/2
  CHECKS "-DSTDERR_0=--shard excludes --slurm" -DNO_FILE=results)
rmdp_cli_test(run_submit_without_slurm EXIT 2 ARGS run ${RMDP_SWEEP} --submit
  CHECKS "-DSTDERR_0=--submit requires --slurm" -DNO_FILE=results)

# SIGKILL at ten moments of a sweep, resumed each time: no run folder is ever incomplete and the
# result equals an uninterrupted run byte for byte.
rmdp_add_test(test_run_kill
  SOURCES test_run_kill.cpp
  DEPENDS rmdp::model nlohmann_json::nlohmann_json)
if(TARGET test_run_kill)  # not built when RMDP_UNIT_TESTS is UNSANITIZED
  target_compile_definitions(test_run_kill PRIVATE RMDP_EXECUTABLE="$<TARGET_FILE:rmdp>")
  add_dependencies(test_run_kill rmdp)
endif()

# rmdp report: a study's output folder as tables, curves, a summary and figures.
rmdp_cli_test(report_help EXIT 0 ARGS report --help
  CHECKS "-DSTDOUT_0=Usage: rmdp report" "-DSTDOUT_1=--window W" "-DSTDOUT_2=--no-figures"
         "-DSTDOUT_3=-o,--output DIR" "-DSTDOUT_4=Exit status: 0 when the report is written")
rmdp_cli_test(report_not_a_study EXIT 1 ARGS report empty
  CHECKS -DMKDIR=empty "-DSTDERR_0=^rmdp: error: \"empty\" is not a study's output folder: it has no study\\.json\n$"
         -DNO_FILE=empty/report)
rmdp_cli_test(report_window_zero EXIT 2 ARGS report empty --window 0
  CHECKS -DMKDIR=empty "-DSTDERR_0=--window" -DNO_FILE=empty/report)
# rmdp run then rmdp report on a small study: tables, summary, figures, a missing run, no gnuplot.
add_test(NAME cli.report_study
  COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/report_study"
    "-DEXPERIMENT=${RMDP_CLI_DATA}/report.toml" -P "${CMAKE_CURRENT_SOURCE_DIR}/report_study.cmake")
set_tests_properties(cli.report_study PROPERTIES TIMEOUT 120 LABELS cli)

# The convention every command follows (docs/cli.md, "Conventions"): exit statuses, removed and
# conflicting flags, the version, the help run bare, progress that ends its line.
#
# Exit statuses, one row per command and case: "name|exit|stderr pattern|arguments...". 0
# success, 1 an error in an input (a missing file, named with its flag), 2 a bad command line.
# 3 (runs waiting for other shards) is cli.run_shards', 130/143 cli.run_signals' and
# cli.progress_interrupted_*', 4 example.navigation_claims_not_reproduced's.
set(RMDP_SWEEP_CORRIDOR "${RMDP_CLI_DATA}/corridor_study.toml")
set(exit_cases
  "check_ok|0||check|${RMDP_CORRIDOR}"
  "check_missing_file|1|^rmdp: error: FILE \"no-such\\.rmdp\": no such file|check|no-such.rmdp"
  "check_bad_flag|2|^The following argument was not expected: --frob|check|${RMDP_CORRIDOR}|--frob"
  "compile_ok|0||compile|${RMDP_CORRIDOR}|-o|m.json"
  "compile_missing_file|1|no-such\\.rmdp|compile|no-such.rmdp|-o|m.json"
  "compile_missing_output|2|--output is required|compile|${RMDP_CORRIDOR}"
  "abstract_ok|0||abstract|${RMDP_CORRIDOR}|--output|a.txt"
  "abstract_missing_file|1|no-such\\.rmdp|abstract|no-such.rmdp"
  "abstract_bad_format|2|^--format: |abstract|${RMDP_CORRIDOR}|--format|xml"
  "learn_ok|0||learn|${RMDP_CORRIDOR}|--algo|sarsa|--episodes|3|-j|2|--runs|2"
  "learn_missing_file|1|no-such\\.rmdp|learn|no-such.rmdp|--algo|sarsa"
  "learn_missing_reuse|1|^rmdp: error: --reuse: cannot read \"no-such\\.json\": it does not exist\n$|learn|${RMDP_CORRIDOR}|--algo|s2l|--reuse|no-such.json"
  "learn_reuse_folder|1|^rmdp: error: --reuse: cannot read \"d\": it is a folder\n$|learn|${RMDP_CORRIDOR}|--algo|s2l|--reuse|d"
  "learn_bad_jobs|2|^--jobs: expected a number of threads in \\[1, 256\\], got 0\n|learn|${RMDP_CORRIDOR}|--algo|sarsa|-j|0"
  "show_ok|0||show|${RMDP_NAVIGATION}|-t|goal=4"
  "show_missing_file|1|no-such\\.rmdp|show|no-such.rmdp|--map|${PROJECT_SOURCE_DIR}/domains/navigation.map"
  "show_missing_map|1|^rmdp: error: --map: cannot read \"no-such\\.map\": it does not exist\n$|show|${RMDP_NAVIGATION}|--map|no-such.map"
  "show_missing_policy|1|^rmdp: error: --policy: cannot read \"no-such\\.json\": it does not exist\n$|show|${RMDP_NAVIGATION}|--policy|no-such.json"
  "show_picture_format|2|^--output: the picture's format is its name's extension, \\.png or \\.svg or \\.pdf, got \"map\\.jpg\"\n|show|${RMDP_NAVIGATION}|-o|map.jpg"
  "run_ok|0||run|${RMDP_SWEEP_CORRIDOR}|-o|s|-j|2"
  "run_missing_file|1|no-such\\.toml|run|no-such.toml"
  "run_bad_shard|2|^--shard: |run|${RMDP_SWEEP_CORRIDOR}|--shard|0/1"
  "report_missing_folder|1|^rmdp: error: cannot read the study's folder \"no-such\": it does not exist\n$|report|no-such"
  "report_bad_window|2|^--window: |report|d|--window|0"
  # Removed names: what to write instead, before anything else is looked at.
  "removed_export|2|^rmdp: error: --export was renamed -o/--output\n$|compile|no-such.rmdp|--export|m.json"
  "removed_export_equals|2|^rmdp: error: --export was renamed -o/--output\n$|compile|${RMDP_CORRIDOR}|--export=m.json"
  "removed_learn_out|2|^rmdp: error: --out was renamed -o/--output\n$|learn|${RMDP_CORRIDOR}|--algo|sarsa|--out|o"
  "removed_run_out|2|^rmdp: error: --out was renamed -o/--output\n$|run|${RMDP_SWEEP_CORRIDOR}|--out|o"
  "removed_report_out|2|^rmdp: error: --out was renamed -o/--output\n$|report|d|--out|o"
  "removed_png|2|^rmdp: error: --png was renamed -o/--output\n$|show|${RMDP_NAVIGATION}|--png|m.png"
  "removed_svg|2|^rmdp: error: --svg was renamed -o/--output\n$|show|${RMDP_NAVIGATION}|--svg"
  # Conflicting flags.
  "conflict_learn_progress|2|^--progress excludes --no-progress\n|learn|${RMDP_CORRIDOR}|--algo|sarsa|--progress|--no-progress"
  "conflict_run_progress|2|^--progress excludes --no-progress\n|run|${RMDP_SWEEP_CORRIDOR}|--no-progress|--progress"
  "conflict_report_gnuplot|2|^--no-figures excludes --gnuplot\n|report|d|--no-figures|--gnuplot|gnuplot"
  "conflict_learn_reuse_algo|2|^--reuse: needs --algo s2l|learn|${RMDP_CORRIDOR}|--algo|sarsa|--reuse|p.json"
  "conflict_learn_save_sarsa|2|^--save-abstract-policy: needs an abstract level|learn|${RMDP_CORRIDOR}|--algo|sarsa|--save-abstract-policy|p.json")
foreach(case IN LISTS exit_cases)
  string(REPLACE "|" ";" fields "${case}")
  list(POP_FRONT fields name code message)
  set(checks "-DMKDIR=d" "-DNO_FILE=o")
  if(NOT message STREQUAL "")
    list(APPEND checks "-DSTDERR_0=${message}")
  endif()
  if(code EQUAL 0)
    list(APPEND checks "-DSTDERR_NOT_0=error")
  elseif(code EQUAL 2)
    list(APPEND checks "-DSTDOUT_NOT_0=.")  # nothing was done
  endif()
  rmdp_cli_test(exit_${name} EXIT ${code} ARGS ${fields} CHECKS ${checks})
endforeach()

# `rmdp` alone prints what `rmdp --help` prints, to stdout, and exits 0; the version line has the
# commit of this checkout (or "unknown"); -V is --version; each command's --help lists the flags
# its section of docs/cli.md lists, and no others.
foreach(mode bare version short_version)
  add_test(NAME cli.convention_${mode}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DVERSION=${PROJECT_VERSION}" "-DMODE=${mode}" -P "${CMAKE_CURRENT_SOURCE_DIR}/convention.cmake")
  set_tests_properties(cli.convention_${mode} PROPERTIES TIMEOUT 60 LABELS cli)
endforeach()

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli.help_flags_documented
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_help_flags.py"
      "$<TARGET_FILE:rmdp>" "${PROJECT_SOURCE_DIR}/docs/cli.md")
  set_tests_properties(cli.help_flags_documented PROPERTIES TIMEOUT 60 LABELS cli)
endif()

# A progress line ends with a newline when the command is interrupted (and the status is the
# signal's, 130) and when an error stops it.
foreach(command learn run)
  add_test(NAME cli.progress_interrupted_${command}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/progress_${command}"
      "-DSUBCOMMAND=${command}" "-DDOMAIN=${RMDP_KEYS_DOORS}" "-DEXPERIMENT=${RMDP_SWEEP}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/progress_line.cmake")
  set_tests_properties(cli.progress_interrupted_${command} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
# A long compilation shows its progress when stderr is a terminal (the CLI's isatty test).
foreach(command check compile)
  add_test(NAME cli.compile_progress_on_terminal_${command}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>" "-DSUBCOMMAND=${command}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/compile_progress_${command}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_progress.cmake")
  set_tests_properties(cli.compile_progress_on_terminal_${command} PROPERTIES TIMEOUT 120 LABELS cli)
endforeach()
rmdp_cli_test(progress_error EXIT 1 ARGS run ${RMDP_CLI_DATA}/run_error.toml -o o --progress
  CHECKS "-DSTDERR_0=^\rrmdp run: runs 0/[0-9]+, [^\n]*\n(\r[^\n]*\n)*rmdp: error: ")
