# example.navigation_variants_claims: the claims check of a study with four variants (the goals
# with distance=path, the domain's default, and distance=manhattan, their tasks interleaved, x
# S2L-RL with reuse at epsilon 0.2 and 0.9; the other parts sweep nothing and serve both
# epsilons). Checks the per-variant outputs, the side by side ones (variants.csv, summary.json,
# fragments.md with the sensitivity blocks only), --require across the variants (exit 4 naming
# each variant where the claim fails, and only those) and --variant.
#   cmake -DPROGRAM=<rmdp_navigation_claims> -DSTUDY=<study folder> -DWORK=<folder>
#     -P check_variants.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(check_run expected out err)
  execute_process(COMMAND "${PROGRAM}" "${STUDY}" --no-plots ${ARGN}
    RESULT_VARIABLE status OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT status EQUAL expected)
    message(FATAL_ERROR "${ARGN}: expected exit status ${expected}, got ${status}\n${o}\n${e}")
  endif()
  set(${out} "${o}" PARENT_SCOPE)
  set(${err} "${e}" PARENT_SCOPE)
endfunction()

# Each block of `names` once, begin before end, in this order; no block of the other kind.
function(check_blocks file other)
  file(READ "${file}" text)
  set(at 0)
  foreach(name IN LISTS ARGN)
    string(FIND "${text}" "<!-- begin generated ${name} -->\n" begin)
    string(FIND "${text}" "<!-- end generated ${name} -->\n" end)
    string(FIND "${text}" "<!-- begin generated ${name} -->" last REVERSE)
    if(begin LESS at OR end LESS begin OR NOT last EQUAL begin)
      message(FATAL_ERROR "${file}: block ${name} missing, repeated or out of order:\n${text}")
    endif()
    set(at ${end})
  endforeach()
  if(text MATCHES "generated ${other}")
    message(FATAL_ERROR "${file} has ${other} blocks:\n${text}")
  endif()
  if(text MATCHES "nan|n/a%")
    message(FATAL_ERROR "${file}: an undefined number:\n${text}")
  endif()
endfunction()

set(labels "epsilon=0.2" "epsilon=0.9" "distance=manhattan,epsilon=0.2"
  "distance=manhattan,epsilon=0.9")
set(sensitivity sensitivity-variants sensitivity-claims sensitivity-abstract-states
  sensitivity-usage sensitivity-criteria)
set(reproduction reproduction-tasks reproduction-figure1 reproduction-figure3
  reproduction-figure4 reproduction-diagnostics reproduction-claims)

# 1. Every variant, a claim that holds in all of them; over the outputs of a check of one variant
# in the same folder, which must go.
check_run(0 out err -o "${WORK}/claims" --variant V2)
check_run(0 out err -o "${WORK}/claims" --require abstract-below-optimum)
foreach(file variants.csv fragments.md report.txt summary.json)
  if(NOT EXISTS "${WORK}/claims/${file}")
    message(FATAL_ERROR "no ${file} at the top of -o")
  endif()
endforeach()
foreach(label IN LISTS labels)
  foreach(file figure1.csv figure3.csv figure4.csv report.txt summary.json fragments.md
      map_policy_goal4.txt)
    if(NOT EXISTS "${WORK}/claims/${label}/${file}")
      message(FATAL_ERROR "variant ${label} has no ${file}")
    endif()
  endforeach()
  check_blocks("${WORK}/claims/${label}/fragments.md" sensitivity ${reproduction})
endforeach()
check_blocks("${WORK}/claims/fragments.md" reproduction ${sensitivity})
if(EXISTS "${WORK}/claims/figure1.csv")
  message(FATAL_ERROR "a study of several variants has figure1.csv at the top of -o")
endif()
# The claim that fails at epsilon 0.9 (reuse is worse than no reuse there), side by side.
file(READ "${WORK}/claims/variants.csv" rows)
string(REGEX MATCHALL "\n" newlines "${rows}")
list(LENGTH newlines n)
if(NOT n EQUAL 53)  # a header, 4 variants x (9 claims + 4 criteria)
  message(FATAL_ERROR "variants.csv has ${n} lines, expected 53")
endif()
foreach(row "V1,epsilon=0.2,reuse-above-s2l-early,true," "V2,epsilon=0.9,reuse-above-s2l-early,false,"
    "V3,\"distance=manhattan,epsilon=0.2\",reuse-above-s2l-early,false,"
    "V4,\"distance=manhattan,epsilon=0.9\",abstract-states,false,")
  string(FIND "${rows}" "\n${row}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "variants.csv has no row starting ${row}:\n${rows}")
  endif()
endforeach()
file(READ "${WORK}/claims/summary.json" summary)
string(JSON count LENGTH "${summary}" variants)
string(JSON label GET "${summary}" variants 3 label)
string(JSON distance GET "${summary}" variants 3 task_parameters distance)
string(JSON default_distance GET "${summary}" variants 0 task_parameters distance)
if(NOT count EQUAL 4 OR NOT label STREQUAL "distance=manhattan,epsilon=0.9"
   OR NOT distance STREQUAL "manhattan" OR NOT default_distance STREQUAL "path")
  message(FATAL_ERROR "summary.json: variants ${count}, the fourth ${label} distance ${distance}, "
    "the first distance ${default_distance}")
endif()
file(READ "${WORK}/claims/fragments.md" fragments)
if(NOT fragments MATCHES "\\| `reuse-above-s2l-early` \\| holds: [^|]+\\| \\*\\*fails\\*\\*: ")
  message(FATAL_ERROR "fragments.md: reuse-above-s2l-early is not holds in V1, fails in V2")
endif()

# 2. A claim that fails in three of the variants: each named, the other not.
check_run(4 out err -o "${WORK}/claims" --require reuse-above-s2l-early)
if(NOT err MATCHES "reuse-above-s2l-early does not hold in variant V2 epsilon=0.9: "
   OR NOT err MATCHES "in variant V3 distance=manhattan,epsilon=0.2: "
   OR NOT err MATCHES "in variant V4 distance=manhattan,epsilon=0.9: " OR err MATCHES "V1")
  message(FATAL_ERROR "--require across variants:\n${err}")
endif()

# 3. One variant: a study of one, the reproduction blocks at the top of -o (over the outputs of
# all of them, whose variants.csv must go).
check_run(0 out err -o "${WORK}/claims" --variant V1 --require reuse-above-s2l-early)
check_blocks("${WORK}/claims/fragments.md" sensitivity ${reproduction})
file(READ "${WORK}/claims/report.txt" report)
if(NOT report MATCHES "\nvariant: V1 epsilon=0.2 \\(distance=path, epsilon=0.2\\) of 4\n" OR EXISTS
   "${WORK}/claims/variants.csv")
  message(FATAL_ERROR "--variant V1:\n${report}")
endif()
check_run(1 out err -o "${WORK}/none" --variant no-such)
if(NOT err MATCHES "has no variant \"no-such\" \\(its variants: V1 epsilon=0.2, V2 epsilon=0.9, ")
  message(FATAL_ERROR "--variant no-such:\n${err}")
endif()
file(REMOVE_RECURSE "${WORK}")
