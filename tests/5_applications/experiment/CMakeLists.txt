# Repeated runs of one agent on one task: seeds, threads, outputs.
rmdp_add_test(test_experiment
  SOURCES test_experiment.cpp
  DEPENDS rmdp::experiment rmdp::gridworld rmdp::domain)

# Estimates over runs, and a study's output folder read back.
rmdp_add_test(test_stored_results
  SOURCES test_statistics.cpp test_stored_study.cpp
  DEPENDS rmdp::experiment nlohmann_json::nlohmann_json)
