rmdp_add_test(test_core
  SOURCES test_vocabulary.cpp test_state_description.cpp test_tabular_rmdp.cpp
          test_tabular_environment.cpp test_random.cpp test_atomic_file.cpp
  DEPENDS rmdp::core rmdp::gridworld)
