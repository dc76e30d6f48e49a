# Benchmarks: speed goals live here, never in timed unit tests (see docs/performance.md).
find_package(CLI11 CONFIG REQUIRED)

# Sarsa(lambda) steps per second, library vs a swap-and-pop sparse trace list.
# Smoke run (quick, for a CTest test): rmdp_sarsa_bench --episodes 5 --runs 1 --warmup 0
rmdp_add_executable(rmdp_sarsa_bench
  SOURCES sarsa_bench.cpp
  DEPENDS rmdp::learn rmdp::gridworld CLI11::CLI11)
