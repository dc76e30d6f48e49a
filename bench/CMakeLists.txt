# Benchmarks: speed goals live here, never in timed unit tests (see docs/performance.md).

# Sarsa(lambda) steps per second, library vs a swap-and-pop sparse trace list, on the gridworld,
# navigation (its allowed actions; every action allowed) and open grids of 10^5 and 10^6 cells.
rmdp_add_executable(rmdp_sarsa_bench
  SOURCES sarsa_bench.cpp
  DEPENDS rmdp::learn rmdp::gridworld rmdp::domain CLI11::CLI11)
target_compile_definitions(rmdp_sarsa_bench PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# States compiled per second at ~1e4 and ~1e5 states (docs/performance.md).
rmdp_add_executable(rmdp_compile_bench
  SOURCES compile_bench.cpp
  DEPENDS rmdp::domain CLI11::CLI11)

# Bytes per state held after compiling the taxi-like domain (target <= 700) and the peak resident
# memory per state during the compilation (docs/performance.md).
rmdp_add_executable(rmdp_compile_memory_bench
  SOURCES compile_memory_bench.cpp
  DEPENDS rmdp::domain CLI11::CLI11)

# Conditional and universal effects against the same dynamics in plain listed outcomes: cost per
# state, target <= 1.5x (docs/performance.md).
rmdp_add_executable(rmdp_effects_compile_bench
  SOURCES effects_compile_bench.cpp
  DEPENDS rmdp::domain CLI11::CLI11)

# A PPDDL domain compiled against its .rmdp translation (ratio at most 1.2; docs/performance.md).
rmdp_add_executable(rmdp_ppddl_compile_bench
  SOURCES ppddl_compile_bench.cpp
  DEPENDS rmdp::ppddl rmdp::domain rmdp::dsl CLI11::CLI11)
target_compile_definitions(rmdp_ppddl_compile_bench PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Abstraction speed: 10^5 states abstracted under 2 s; verification of the shipped domains under 5 s.
rmdp_add_executable(rmdp_abstraction_bench
  SOURCES abstraction_bench.cpp
  DEPENDS rmdp::abstraction rmdp::domain CLI11::CLI11)
target_compile_definitions(rmdp_abstraction_bench PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# S2L-RL steps per second against Sarsa(lambda) on the benchmark gridworld (at least 0.6x).
rmdp_add_executable(rmdp_s2l_bench
  SOURCES s2l_bench.cpp
  DEPENDS rmdp::agents rmdp::gridworld CLI11::CLI11)

# The paper-scale navigation study: the purpose-built reference loop against experiment::run_study
# (wall-time ratio at most 1.05, persistence at most 5% of it; docs/performance.md).
rmdp_add_executable(rmdp_experiment_bench
  SOURCES experiment_bench.cpp
  DEPENDS rmdp::experiment rmdp::transfer rmdp::domain rmdp::abstraction CLI11::CLI11 Threads::Threads)
target_compile_definitions(rmdp_experiment_bench PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Exact policy evaluation: plain SparseLU against the chosen method on grids up to 10^6 states and a
# generated logistics domain (docs/performance.md).
rmdp_add_executable(rmdp_eval_bench
  SOURCES eval_bench.cpp
  DEPENDS rmdp::eval rmdp::gridworld rmdp::domain rmdp::dsl CLI11::CLI11)

# Smoke runs: the benchmarks keep working (these assert nothing about speed).
if(RMDP_BUILD_TESTS)
  add_test(NAME bench.sarsa_smoke COMMAND rmdp_sarsa_bench --episodes 5 --runs 1 --warmup 0
    --models gridworld,navigation,navigation-all,grid-1000)
  add_test(NAME bench.compile_smoke COMMAND rmdp_compile_bench --small 5 --large 10 --repetitions 1)
  add_test(NAME bench.compile_memory_smoke
    COMMAND rmdp_compile_memory_bench --width 4 --passengers 2)
  add_test(NAME bench.effects_compile_smoke
    COMMAND rmdp_effects_compile_bench --width 3 --boxes 2 --repetitions 1)
  add_test(NAME bench.abstraction_smoke
    COMMAND rmdp_abstraction_bench --grid 10 --synthetic 200 --synthetic-plain 100 --repetitions 1)
  add_test(NAME bench.ppddl_compile_smoke COMMAND rmdp_ppddl_compile_bench --repetitions 1
    --domain "${PROJECT_SOURCE_DIR}/domains/ppddl/elevators/domain.pddl"
    --problem "${PROJECT_SOURCE_DIR}/domains/ppddl/elevators/p01.pddl")
  add_test(NAME bench.s2l_smoke COMMAND rmdp_s2l_bench --episodes 5 --runs 1)
  add_test(NAME bench.eval_smoke COMMAND rmdp_eval_bench --grid 10 50 --trucks 1 --packages 2
    --cities 1 --repetitions 1 --reuse-solves 10)
  add_test(NAME bench.experiment_smoke
    COMMAND rmdp_experiment_bench --scale 0.01 --repetitions 1 --check --tmp "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(bench.sarsa_smoke bench.compile_smoke bench.abstraction_smoke bench.s2l_smoke
    bench.experiment_smoke bench.effects_compile_smoke bench.ppddl_compile_smoke bench.eval_smoke
    bench.compile_memory_smoke
    PROPERTIES TIMEOUT 120 LABELS bench)
  # The consumer's compile time against the headers of another revision (here the same one) needs
  # a git checkout.
  if(EXISTS "${PROJECT_SOURCE_DIR}/.git")
    add_test(NAME bench.consumer_compile_time_smoke
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/consumer_compile_time.sh" --rounds 1 HEAD)
    set_tests_properties(bench.consumer_compile_time_smoke PROPERTIES TIMEOUT 120 LABELS bench
      PASS_REGULAR_EXPRESSION "ratio: [0-9]+\\.[0-9][0-9]")
    # The quick start's time against another revision's (here the same tree's), at a tiny scale
    # and with this build's rmdp on both sides: the timing and the ratio, not the baseline build.
    add_test(NAME bench.quickstart_time_smoke
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/quickstart_time.sh" --rounds 1 --build "${PROJECT_BINARY_DIR}"
        --baseline-build "${PROJECT_BINARY_DIR}" --set experiment.runs=1 --set experiment.episodes=20 HEAD)
    set_tests_properties(bench.quickstart_time_smoke PROPERTIES TIMEOUT 120 LABELS bench
      PASS_REGULAR_EXPRESSION "ratio: [0-9]+\\.[0-9][0-9] \\(CPU time")
  endif()
  if(RMDP_PYTHON)
    # env.step driven from Python against a bare pybind11 call returning the same 5-tuple.
    add_test(NAME bench.python_step_smoke
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/python_step_bench.py" --quick)
    set_tests_properties(bench.python_step_smoke PROPERTIES TIMEOUT 120 LABELS bench
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
      PASS_REGULAR_EXPRESSION "ratio [0-9]+\\.[0-9][0-9]")
  endif()
endif()

# Prolog engines in parallel: parallel()'s cost per call, thread-local against dynamic fluents,
# and the cost per state with 1, 2 and 4 workers (docs/performance.md).
rmdp_add_executable(rmdp_kb_parallel_bench
  SOURCES kb_parallel_bench.cpp
  DEPENDS rmdp::kb CLI11::CLI11)

# rmdp.learn against the same learning through the C++ API: the C++ side of
# bench/python_learn_bench.py (target: Python within 5%; docs/python.md, "Performance").
rmdp_add_executable(rmdp_learn_api_bench
  SOURCES learn_api_bench.cpp
  DEPENDS rmdp::experiment rmdp::domain rmdp::abstraction CLI11::CLI11)
target_compile_definitions(rmdp_learn_api_bench PRIVATE RMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(RMDP_BUILD_TESTS)
  add_test(NAME bench.learn_api_smoke COMMAND rmdp_learn_api_bench --episodes 5 --runs 2)
  set_tests_properties(bench.learn_api_smoke PROPERTIES TIMEOUT 120 LABELS bench
    PASS_REGULAR_EXPRESSION "^seconds [0-9.]+ cpu [0-9.]+ steps [0-9]+ library [0-9.]+")
  if(RMDP_PYTHON)
    add_test(NAME bench.python_learn_smoke
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/python_learn_bench.py"
        --binary "$<TARGET_FILE:rmdp_learn_api_bench>" --episodes 20 --runs 2 --repetitions 1)
    set_tests_properties(bench.python_learn_smoke PROPERTIES TIMEOUT 120 LABELS bench
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
      PASS_REGULAR_EXPRESSION "ratio Python / C\\+\\+: [0-9.]+ wall")
  endif()
endif()
