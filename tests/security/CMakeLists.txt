# The attack regression corpus: one CTest test security.<case> per attack of docs/security.md,
# each running the rmdp program once through run_case.sh (see there for what every case must
# satisfy: exit code, no signal, a message at the file and line without internal names, the time
# limit + 1 s, no escape marker, nothing half-written). Small inputs are cases/<case>.rmdp; large
# ones and FIFOs, devices and links are written at test time by generate.sh.
#
# rmdp_security_case(<case> EXPECT ok|error|usage|any LIMIT <seconds> [STDERR <regex>]
#   [STDERR_NOT <regex>] [NO_FILE <path>] [SLOW] ARGS <arg>...)  (SLOW: label slow, not under ASan)
# EXPECT is the behaviour the case must show: ok (exit 0), error (exit 1 or 2), usage (exit 2), any
# (0, 1 or 2: the input is legal but must not crash or overrun its limit). LIMIT is the time the
# case may take (its --time-limit, or the front end's budget).

set(RMDP_SECURITY_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
if(RMDP_SANITIZE)
  # ASan cannot run under a virtual-memory ulimit (run_case.sh uses its RSS limit instead) and is
  # several times slower.
  set(_rmdp_security_env RMDP_SECURITY_VMEM_KB=0 RMDP_SECURITY_SLACK=30)
endif()

function(rmdp_security_case name)
  cmake_parse_arguments(ARG "SLOW" "EXPECT;LIMIT;STDERR;STDERR_NOT;NO_FILE" "ARGS" ${ARGN})
  # The slow cases (minutes of compilation) run in the plain build only: under ASan they would
  # take a large share of the CI budget.
  if(ARG_SLOW AND RMDP_SANITIZE)
    return()
  endif()
  set(cmd bash "${RMDP_SECURITY_DIR}/run_case.sh" --rmdp "$<TARGET_FILE:rmdp>" --case ${name}
    --cases "${RMDP_SECURITY_DIR}/cases" --work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}"
    --expect ${ARG_EXPECT} --limit ${ARG_LIMIT})
  foreach(option STDERR STDERR_NOT NO_FILE)
    if(DEFINED ARG_${option})
      string(TOLOWER "${option}" flag)
      string(REPLACE "_" "-" flag "${flag}")
      list(APPEND cmd --${flag} "${ARG_${option}}")
    endif()
  endforeach()
  add_test(NAME security.${name} COMMAND ${cmd} -- ${ARG_ARGS})
  math(EXPR timeout "${ARG_LIMIT} + 120")
  set(labels security)
  if(ARG_SLOW)
    list(APPEND labels slow)
  endif()
  set_tests_properties(security.${name} PROPERTIES TIMEOUT ${timeout} LABELS "${labels}"
    PASS_REGULAR_EXPRESSION "security\\.${name}: PASS" SKIP_REGULAR_EXPRESSION "security\\.${name}: SKIPPED"
    ENVIRONMENT "RMDP_SECURITY_CLI_DATA=${PROJECT_SOURCE_DIR}/tests/5_applications/cli/data;RMDP_SECURITY_DOMAINS=${PROJECT_SOURCE_DIR}/domains;${_rmdp_security_env}")
endfunction()

# A file:line location in the case's own input (the message must point into the user's file).
function(rmdp_security_at var file)
  string(REPLACE "." "\\." escaped "${file}")
  set(${var} "${escaped}:[0-9]+" PARENT_SCOPE)
endfunction()

# --- the sandbox escape: attribute and coroutining hooks that call an unchecked goal ----------
# The payload touches @MARKER@; each must be refused with an error at its line, and the marker
# must not exist.
foreach(case escape_kb_clause escape_directive escape_initialization escape_dsl_goal escape_freeze
        escape_when escape_put_attrs escape_split_goal)
  rmdp_security_at(at ${case}.rmdp)
  rmdp_security_case(${case} EXPECT error LIMIT 5 STDERR "${at}" ARGS check ${case}.rmdp)
endforeach()

# --- deep nesting (20,000 levels) in each shape, in a kb fact and in a DSL goal: a clear error
# (or, if the engine handles the depth, success), never a stack overflow.
foreach(shape parens compound list plus)
  foreach(place goal fact)
    rmdp_security_case(nest_${shape}_${place} EXPECT any LIMIT 5 STDERR "input\\.rmdp:[0-9]+"
      ARGS check input.rmdp)
  endforeach()
endforeach()

# --- includes: depth, expansion, and files that are not regular ---------------------------------
rmdp_security_case(include_chain EXPECT error LIMIT 5 STDERR "inc[0-9]+\\.rmdp:[0-9]+" ARGS check input.rmdp)
rmdp_security_case(include_bomb EXPECT error LIMIT 5 STDERR "bomb[0-9]+\\.rmdp:[0-9]+" ARGS check input.rmdp)
rmdp_security_case(include_fifo EXPECT error LIMIT 5 STDERR "input\\.rmdp:1:" ARGS check input.rmdp)
rmdp_security_case(kb_include_fifo EXPECT error LIMIT 5 STDERR "input\\.rmdp:[0-9]+:" ARGS check input.rmdp)
foreach(case include_urandom include_zero kb_include_zero facts_include_urandom include_nul)
  rmdp_security_case(${case} EXPECT error LIMIT 5 STDERR "${case}\\.rmdp:2:" ARGS check ${case}.rmdp)
endforeach()
rmdp_security_case(check_dev_zero EXPECT error LIMIT 5 STDERR "/dev/zero" ARGS check /dev/zero)

# --- front-end sizes -----------------------------------------------------------------------------
rmdp_security_case(huge_range EXPECT error LIMIT 5 STDERR "huge_range\\.rmdp:3:" ARGS check huge_range.rmdp)
rmdp_security_case(comma_chain EXPECT any LIMIT 2 STDERR "input\\.rmdp:[0-9]+" ARGS check input.rmdp --time-limit 2)
rmdp_security_case(negation_chain EXPECT any LIMIT 2 STDERR "input\\.rmdp:[0-9]+" ARGS check input.rmdp --time-limit 2)
rmdp_security_case(many_kb_blocks EXPECT any LIMIT 5 STDERR "input\\.rmdp:[0-9]+" ARGS check input.rmdp --time-limit 2)
rmdp_security_case(comment_eof EXPECT error LIMIT 5 STDERR "comment_eof\\.rmdp:[0-9]+" ARGS check comment_eof.rmdp)

# --- limits that must hold (--time-limit 1 or 2: the case must end within it + 1 s) ------------
rmdp_security_case(catch_retry_loop EXPECT error LIMIT 1 STDERR "catch_retry_loop\\.rmdp:[0-9]+"
  ARGS check catch_retry_loop.rmdp --time-limit 1)
foreach(case huge_atom big_power msort_large)
  rmdp_security_case(${case} EXPECT error LIMIT 2 STDERR "${case}\\.rmdp:[0-9]+" ARGS check ${case}.rmdp --time-limit 2)
endforeach()
# Computed outcomes: 65,536 states must compile (memory per outcome query must be released).
rmdp_security_case(computed_outcomes_many_states EXPECT ok LIMIT 240 SLOW ARGS check input.rmdp)
# 2^30 states: the memory budget (or a state cap with an estimate) must stop it with a message.
rmdp_security_case(thirty_switches EXPECT error LIMIT 60 STDERR "states|memory" SLOW ARGS check input.rmdp)

# --- the knowledge base must not change the task, the static facts, or load libraries ----------
foreach(case retract_param retract_static abort_directive abort_goal use_module_process_goal
        use_module_process_initialization)
  rmdp_security_at(at ${case}.rmdp)
  rmdp_security_case(${case} EXPECT error LIMIT 5 STDERR "${at}" STDERR_NOT "time limit|time_limit"
    ARGS check ${case}.rmdp)
endforeach()

# --- outputs ------------------------------------------------------------------------------------
rmdp_security_case(export_symlink EXPECT any LIMIT 10 ARGS compile @DATA@/corridor.rmdp -o model.json)
rmdp_security_case(export_fifo EXPECT error LIMIT 10 STDERR "model\\.json" ARGS compile @DATA@/corridor.rmdp -o model.json)
rmdp_security_case(export_device EXPECT error LIMIT 10 STDERR "dev-null" ARGS compile @DATA@/corridor.rmdp --output dev-null)
rmdp_security_case(stale_temporaries EXPECT ok LIMIT 10 ARGS compile @DATA@/corridor.rmdp -o model.json)
rmdp_security_case(out_empty EXPECT error LIMIT 10 STDERR "--output"
  ARGS learn @DOMAINS@/keys_doors.rmdp --algo sarsa --episodes 5 --output "")
rmdp_security_case(run_pattern_twice EXPECT ok LIMIT 30
  ARGS learn @DOMAINS@/keys_doors.rmdp --algo s2l --episodes 5 --runs 2 --save-abstract-policy "p{run}-{run}.json")
# The path is checked before learning: 10^7 episodes would take far longer than the limit.
rmdp_security_case(save_policy_bad_path EXPECT error LIMIT 3 STDERR "/proc/rmdp-no"
  ARGS learn @DOMAINS@/keys_doors.rmdp --algo s2l --episodes 10000000 --save-abstract-policy /proc/rmdp-no/p.json)

# --- flags: NaN, infinities, out-of-range seeds and sizes, refused at parse time ----------------
set(_kd @DOMAINS@/keys_doors.rmdp --algo sarsa --episodes 5)
rmdp_security_case(time_limit_nan EXPECT usage LIMIT 5 STDERR "--time-limit" ARGS check @DATA@/corridor.rmdp --time-limit nan)
rmdp_security_case(time_limit_inf EXPECT usage LIMIT 5 STDERR "--time-limit" ARGS check @DATA@/corridor.rmdp --time-limit inf)
rmdp_security_case(epsilon_nan EXPECT usage LIMIT 5 STDERR "--epsilon" ARGS learn ${_kd} --epsilon nan)
rmdp_security_case(learning_rate_nan EXPECT usage LIMIT 5 STDERR "--learning-rate" ARGS learn ${_kd} --learning-rate nan)
rmdp_security_case(initial_q_inf EXPECT usage LIMIT 5 STDERR "--initial-q" ARGS learn ${_kd} --initial-q inf)
rmdp_security_case(seed_negative EXPECT usage LIMIT 5 STDERR "--seed" ARGS learn ${_kd} --seed -1)
rmdp_security_case(seed_2_64 EXPECT usage LIMIT 5 STDERR "--seed" ARGS learn ${_kd} --seed 18446744073709551616)
rmdp_security_case(seed_1e23 EXPECT usage LIMIT 5 STDERR "--seed" ARGS learn ${_kd} --seed 1e23)
rmdp_security_case(runs_huge EXPECT error LIMIT 5 STDERR "--runs" ARGS learn ${_kd} --runs 100000000)
rmdp_security_case(episodes_huge EXPECT error LIMIT 5 STDERR "--episodes"
  ARGS learn @DOMAINS@/keys_doors.rmdp --algo sarsa --episodes 1000000000000)
rmdp_security_case(jobs_huge EXPECT error LIMIT 5 STDERR "--jobs" ARGS learn ${_kd} --runs 2 --jobs 100000)
