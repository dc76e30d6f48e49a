rmdp_add_test(test_model
  SOURCES test_vocabulary.cpp test_state_description.cpp test_tabular_rmdp.cpp
          test_tabular_environment.cpp
  DEPENDS rmdp::model)
