rmdp_add_test(test_learn
  SOURCES test_eligibility_traces.cpp test_policies.cpp test_sarsa_lambda.cpp
  DEPENDS rmdp::learn rmdp::gridworld)
