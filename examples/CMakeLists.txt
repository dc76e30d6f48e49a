# Example programs: the README quick start (navigation: the paper's experiments), the grid world,
# and the program docs/embedding.md walks through (embedding). Each one is also a test.

add_subdirectory(navigation)
add_subdirectory(gridworld)
add_subdirectory(embedding)

# The top level calls enable_testing() before adding this directory when RMDP_BUILD_TESTS is on.
if(RMDP_BUILD_TESTS)
  # Learns a user-written Environment and fails unless the greedy policy is the optimal one.
  add_test(NAME example.embedding COMMAND rmdp_embedding_example)
  # The code docs/embedding.md quotes must still be the example's.
  add_test(NAME example.embedding_doc
    COMMAND "${CMAKE_COMMAND}" "-DDOC=${PROJECT_SOURCE_DIR}/docs/embedding.md"
      "-DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/embedding/embedding_example.cpp"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/embedding/check_doc_sync.cmake")
  # A short run; fails on any error, or if the greedy policy reaches less than 40% of V*. After 300
  # episodes the default seed reaches 0.62 and seeds 1-40 all lie in [0.53, 0.80]; the initial
  # (uniformly tied) greedy policy is at 0.10.
  add_test(NAME example.gridworld
    COMMAND rmdp_gridworld_example --episodes 300 --eval-every 100 --require-ratio 0.4)
  # A reduced-scale reproduction (5 tasks x 8 runs x 100 episodes, figures drawn): fails on any
  # error, or unless S2L-RL is above Sarsa(lambda) over episodes 1-100 and reuse above S2L-RL over
  # episodes 1-10 with non-overlapping 95% confidence intervals. Gaps between the intervals with
  # seed 7: 0.030 and 0.058 (the differences are 0.062 and 0.120); both claims hold for seeds 1-8
  # at this scale. About 2 s in Release.
  add_test(NAME example.navigation_reproduction
    COMMAND rmdp_navigation_reproduction --runs 8 --episodes 100 --eval-every 20 --jobs 2 --seed 7
      --out "${CMAKE_CURRENT_BINARY_DIR}/navigation-reproduction-test"
      --require s2l-above-sarsa-early --require reuse-above-s2l-early)
  # Without gnuplot the CSVs are still written and the program fails with a message that says so.
  add_test(NAME example.navigation_reproduction_without_gnuplot
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:rmdp_navigation_reproduction>"
      "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/navigation-reproduction-no-gnuplot"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/navigation/check_missing_gnuplot.cmake")
  # Its flags share the rmdp program's checks (src/5_applications/cli/flag_checks.hpp): refused at parse time with
  # a short message, and an output folder that cannot be written before any compilation.
  set(flag_cases
    "seed|--seed|-1|^--seed: expected a seed, a whole number in .0, 2\\^64 - 1., got -1\n"
    "jobs|--jobs|100000|^--jobs: at most 256 threads, got 100000\n"
    "runs|--runs|1e3|^--runs: expected a whole number in .1, 100000000., got 1e3\n"
    "out|--out|/proc/rmdp-no|^error: --out: cannot write into the folder \"/proc/rmdp-no\": cannot create files in \"/proc\"")
  set(flag_tests "")
  foreach(case IN LISTS flag_cases)
    string(REPLACE "|" ";" fields "${case}")
    list(GET fields 0 name)
    list(GET fields 1 flag)
    list(GET fields 2 value)
    list(GET fields 3 message)
    string(REGEX MATCH "^.error" runtime "${message}")
    if(runtime)
      set(code 1)
    else()
      set(code 105)  # CLI11's exit code for a value its validator refuses (CLI11_PARSE)
    endif()
    add_test(NAME example.navigation_reproduction_flag_${name}
      COMMAND "${CMAKE_COMMAND}" "-DRMDP=$<TARGET_FILE:rmdp_navigation_reproduction>"
        "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/navigation-flags/${name}" "-DARGS=${flag}|${value}"
        "-DEXPECT_EXIT=${code}" "-DSTDERR_0=${message}" "-DSTDERR_NOT_0=compiled"
        -P "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/run_cli.cmake")
    list(APPEND flag_tests example.navigation_reproduction_flag_${name})
  endforeach()
  set_tests_properties(example.embedding example.embedding_doc example.gridworld example.navigation_reproduction
    example.navigation_reproduction_without_gnuplot ${flag_tests} PROPERTIES TIMEOUT 120 LABELS example)
endif()
