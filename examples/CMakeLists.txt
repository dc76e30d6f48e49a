# Example programs: the README quick start (navigation: the paper's experiments as an experiment
# file and the check of its claims), the grid world,
# and the programs docs/embedding.md shows (embedding). Each one is also a test.

add_subdirectory(navigation)
add_subdirectory(gridworld)
add_subdirectory(embedding)

# The top level calls enable_testing() before adding this directory when RMDP_BUILD_TESTS is on.
if(RMDP_BUILD_TESTS)
  # Learns a user-written Environment and fails unless the greedy policy is the optimal one.
  add_test(NAME example.embedding COMMAND rmdp_embedding_example)
  # From a domain file to S2L-RL with transfer; fails on any error, or when the saved abstract
  # policy is never followed on the second task.
  add_test(NAME example.transfer
    COMMAND rmdp_transfer_example "${PROJECT_SOURCE_DIR}/domains/navigation.rmdp"
      "${CMAKE_CURRENT_BINARY_DIR}/transfer-goal12-policy.json")
  # Every C++ block of docs/embedding.md must be one of these programs, whole and as it is.
  add_test(NAME example.embedding_doc
    COMMAND "${CMAKE_COMMAND}" "-DDOC=${PROJECT_SOURCE_DIR}/docs/embedding.md"
      "-DROOT=${PROJECT_SOURCE_DIR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/embedding/check_doc_sync.cmake")
  # A short run; fails on any error, or if the greedy policy reaches less than 40% of V*. After 300
  # episodes the default seed reaches 0.62 and seeds 1-40 all lie in [0.53, 0.80]; the initial
  # (uniformly tied) greedy policy is at 0.10.
  add_test(NAME example.gridworld
    COMMAND rmdp_gridworld_example --episodes 300 --eval-every 100 --require-ratio 0.4)
  # The paper's study at reduced scale (5 tasks x 8 runs x 100 episodes, seed 7, V^pi every 20
  # episodes), through the commands the quick start runs: `rmdp run` with overrides, `rmdp report`
  # (figures drawn) and the claims check, which fails unless S2L-RL is above Sarsa(lambda) over
  # episodes 1-100 and reuse above S2L-RL over episodes 1-10 with non-overlapping 95% confidence
  # intervals (Student's t). Gaps between the intervals with seed 7: 0.018 and 0.076 (the
  # differences are 0.053 and 0.133); both claims hold for seeds 1-8 at this scale.
  set(navigation_study "${CMAKE_CURRENT_BINARY_DIR}/navigation-study/study")
  add_test(NAME example.navigation_study
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-study"
      "-DARGS=run|${CMAKE_CURRENT_SOURCE_DIR}/navigation/navigation.toml|-o|study|-j|2|--set|experiment.runs=8|--set|experiment.episodes=100|--set|experiment.seed=7|--set|algorithm.abs_active.eval_every=20|--set|algorithm.abs_passive.eval_every=20"
      "-DEXPECT_EXIT=0" "-DFILES=study/study.json"
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
  set_tests_properties(example.navigation_study PROPERTIES FIXTURES_SETUP navigation_study)
  add_test(NAME example.navigation_report COMMAND rmdp report "${navigation_study}")
  add_test(NAME example.navigation_claims
    COMMAND rmdp_navigation_claims "${navigation_study}"
      --require s2l-above-sarsa-early --require reuse-above-s2l-early)
  # A claim that does not hold at this scale (100 episodes: no "late" episodes) named by --require:
  # exit status 4, apart from errors (1) and bad command lines (2), with the claim's evidence.
  add_test(NAME example.navigation_claims_not_reproduced
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-claims-not-reproduced"
      "-DARGS=${navigation_study}|--no-plots|-o|claims|--require|concrete-dominates-late"
      "-DEXPECT_EXIT=4" "-DSTDERR_0=^error: required claim concrete-dominates-late does not hold: "
      "-DFILES=claims/summary.json|claims/fragments.md"
      "-DCONTENT_FILE=claims/fragments.md"
      "-DCONTENT_0=^<!-- begin generated reproduction-tasks -->\n"
      "-DCONTENT_1=\n<!-- end generated reproduction-claims -->\n$"
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
  # The figures it drew: SVG, PNG at the size style.gp sets, PDF; every key outside the plot.
  add_test(NAME example.navigation_figures
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DSTUDY=${navigation_study}" "-DCLAIMS=${CMAKE_CURRENT_BINARY_DIR}/navigation-figures"
      "-DSCRIPTS=${CMAKE_CURRENT_SOURCE_DIR}/navigation"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_figures.cmake")
  set_tests_properties(example.navigation_figures PROPERTIES FIXTURES_REQUIRED navigation_study)
  # Without gnuplot the CSVs are still written and the check fails with a message that says so.
  add_test(NAME example.navigation_claims_without_gnuplot
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DSTUDY=${navigation_study}"
      "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/navigation-claims-no-gnuplot"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_missing_gnuplot.cmake")
  # A study with a run missing is refused, naming how many, before anything is written.
  add_test(NAME example.navigation_claims_missing_runs
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DSTUDY=${navigation_study}"
      "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/navigation-claims-missing-runs"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_missing_runs.cmake")
  # The domain file is found where the runs' provenance says the experiment file was; when it
  # is not there, the check asks for --domain.
  add_test(NAME example.navigation_claims_domain_not_found
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DSTUDY=${navigation_study}" "-DDOMAIN=${PROJECT_SOURCE_DIR}/domains/navigation.rmdp"
      "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/navigation-claims-domain-not-found"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_domain_not_found.cmake")
  set_tests_properties(example.navigation_report example.navigation_claims
    example.navigation_claims_not_reproduced example.navigation_claims_without_gnuplot example.navigation_claims_missing_runs
    example.navigation_claims_domain_not_found
    PROPERTIES FIXTURES_REQUIRED navigation_study)
  # The studies of several variants are the longest example tests (40 s each under the
  # sanitizers); they run in the unsanitized build, where their checks of the outputs are the point.
  # The sanitized build still runs one small study of variants (navigation_variants_disagree) and
  # the navigation study.
  if(NOT RMDP_SANITIZE)
    # A study of four variants at the same reduced scale: the five goals with distance=path (the
    # domain's default, so not in the labels) and distance=manhattan, x S2L-RL with reuse at epsilon
    # 0.2 and 0.9 (the parts that sweep nothing serve both); reuse is leave-one-out among the goals
    # of the same distance (vary = ["goal"]). check_variants.cmake checks the outputs per variant and
    # side by side, --require across the variants and --variant.
    set(navigation_variants "${CMAKE_CURRENT_BINARY_DIR}/navigation-variants/study")
    add_test(NAME example.navigation_variants_study
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-variants"
        "-DARGS=run|${CMAKE_CURRENT_SOURCE_DIR}/navigation/navigation.toml|-o|study|-j|2|--no-progress|--set|experiment.runs=8|--set|experiment.episodes=100|--set|experiment.seed=7|--set|algorithm.abs_active.eval_every=20|--set|algorithm.abs_passive.eval_every=20|--set|domain.0.tasks={goal=[4,12,81,95,181],distance=[\"path\",\"manhattan\"]}|--set|algorithm.s2l_reuse.epsilon=[0.2,0.9]|--set|algorithm.s2l_reuse.transfer={from=\"s2l\",vary=[\"goal\"]}"
        "-DEXPECT_EXIT=0" "-DFILES=study/study.json"
        -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
    set_tests_properties(example.navigation_variants_study PROPERTIES
      FIXTURES_SETUP navigation_variants_study)
    add_test(NAME example.navigation_variants_claims
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_claims>"
        "-DSTUDY=${navigation_variants}"
        "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/navigation-variants-claims"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_variants.cmake")
    set_tests_properties(example.navigation_variants_claims PROPERTIES
      FIXTURES_REQUIRED navigation_variants_study)
    # The sensitivity study (sensitivity.toml: five readings x two action sets, ten variants) at the
    # reduced scale of the tests, seed 7: the claims are decided for every variant, each gets its
    # folder of outputs, and the side-by-side tables are written. docs.reproduction runs it at paper
    # scale.
    set(navigation_sensitivity "${CMAKE_CURRENT_BINARY_DIR}/navigation-sensitivity/study")
    add_test(NAME example.navigation_sensitivity_study
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-sensitivity"
        "-DARGS=run|${CMAKE_CURRENT_SOURCE_DIR}/navigation/sensitivity.toml|-o|study|-j|2|--no-progress|--set|experiment.runs=4|--set|experiment.episodes=60|--set|experiment.seed=7|--set|algorithm.abs_active.eval_every=20|--set|algorithm.abs_passive.eval_every=20"
        "-DEXPECT_EXIT=0" "-DFILES=study/study.json"
        "-DSTDOUT_0=1000 run\\(s\\) finished now"
        -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
    set_tests_properties(example.navigation_sensitivity_study PROPERTIES
      FIXTURES_SETUP navigation_sensitivity_study)
    set(sensitivity_files "claims/fragments.md|claims/variants.csv|claims/summary.json")
    foreach(variant default explore_all=true ties=app ties=app,explore_all=true
            distance=manhattan,ties=away distance=manhattan,ties=away,explore_all=true
            distance=euclidean,ties=away distance=euclidean,ties=away,explore_all=true
            step_cost=h1 step_cost=h1,explore_all=true)
      string(APPEND sensitivity_files "|claims/${variant}/report.txt|claims/${variant}/summary.json")
    endforeach()
    add_test(NAME example.navigation_sensitivity_claims
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp_navigation_claims>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-sensitivity-claims"
        "-DARGS=${navigation_sensitivity}|--no-plots|-o|claims"
        "-DEXPECT_EXIT=0" "-DFILES=${sensitivity_files}"
        "-DSTDOUT_0=V10 "
        "-DSTDOUT_1=abstract-below-optimum"
        -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
    set_tests_properties(example.navigation_sensitivity_claims PROPERTIES
      FIXTURES_REQUIRED navigation_sensitivity_study)
  endif()
  # Two parts that sweep epsilon with values that never agree leave no variant with all five
  # parts: refused, naming the tasks, before anything is written.
  add_test(NAME example.navigation_variants_disagree
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-variants-disagree"
      "-DARGS=run|${CMAKE_CURRENT_SOURCE_DIR}/navigation/navigation.toml|-o|study|-j|2|--no-progress|--set|experiment.runs=2|--set|experiment.episodes=10|--set|algorithm.abs_active.epsilon=[0.1,0.2]|--set|algorithm.s2l_reuse.epsilon=[0.3,0.4]"
      "-DEXPECT_EXIT=0" "-DFILES=study/study.json"
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
  set_tests_properties(example.navigation_variants_disagree PROPERTIES
    FIXTURES_SETUP navigation_variants_disagree)
  add_test(NAME example.navigation_variants_disagree_claims
    COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp_navigation_claims>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-variants-disagree-claims"
      "-DARGS=${CMAKE_CURRENT_BINARY_DIR}/navigation-variants-disagree/study|--no-plots|-o|claims"
      "-DEXPECT_EXIT=1"
      "-DSTDERR_0=^error: [^\n]*: the parts sweep a setting with values that never agree, so no variant of the tasks with the defaults has all five parts\n$"
      "-DNO_FILE=claims"
      -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
  set_tests_properties(example.navigation_variants_disagree_claims PROPERTIES
    FIXTURES_REQUIRED navigation_variants_disagree)
  # Its flags share the rmdp program's checks (src/5_applications/cli/flag_checks.hpp): refused at
  # parse time with a short message; an output folder that cannot be written, or a folder that is
  # not a study, before anything is read or written.
  set(flag_cases
    "window|--window|0|2|^--window: expected a whole number in .1, 100000000., got 0\n"
    "require|--require|no-such-claim|2|^--require: no-such-claim not in .abstract-faster,"
    "no_dir|--no-plots|<empty>|2|^DIR is required"
    "out|-o|/proc/rmdp-no|1|^error: --output: cannot write into the folder \"/proc/rmdp-no\": cannot create files in \"/proc\""
    "removed_out|--out|claims|2|^rmdp_navigation_claims: error: --out was renamed -o/--output\n$"
    "not_a_study|--no-plots|.|1|^error: \"[^\"]*\" is not a study's output folder: it has no study.json")
  set(flag_tests "")
  foreach(case IN LISTS flag_cases)
    string(REPLACE "|" ";" fields "${case}")
    list(GET fields 0 name)
    list(GET fields 1 flag)
    list(GET fields 2 value)
    list(GET fields 3 code)
    list(GET fields 4 message)
    if(name STREQUAL "no_dir")
      set(args "${flag}")
    elseif(name STREQUAL "not_a_study")
      set(args ".|${flag}")
    else()
      set(args "study-that-is-not-read|${flag}|${value}")
    endif()
    add_test(NAME example.navigation_claims_flag_${name}
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp_navigation_claims>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-claims-flags/${name}" "-DARGS=${args}"
        "-DEXPECT_EXIT=${code}" "-DSTDERR_0=${message}" "-DNO_FILE=claims"
        -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
    list(APPEND flag_tests example.navigation_claims_flag_${name})
  endforeach()
  set_tests_properties(example.embedding example.transfer example.embedding_doc example.gridworld
    example.navigation_study example.navigation_report example.navigation_claims
    example.navigation_claims_not_reproduced example.navigation_claims_without_gnuplot
    example.navigation_claims_missing_runs example.navigation_variants_disagree
    example.navigation_variants_disagree_claims ${flag_tests}
    PROPERTIES TIMEOUT 120 LABELS example)
  if(NOT RMDP_SANITIZE)
    set_tests_properties(example.navigation_variants_study example.navigation_variants_claims
      PROPERTIES TIMEOUT 120 LABELS example)
  endif()
endif()
