# Repeated runs of one agent on one task: seeds, threads, outputs.
rmdp_add_test(test_experiment
  SOURCES test_experiment.cpp
  DEPENDS rmdp::experiment rmdp::gridworld rmdp::domain)
