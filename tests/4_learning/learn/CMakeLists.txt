rmdp_add_test(test_learn
  SOURCES test_eligibility_traces.cpp test_greedy_policy.cpp test_epsilon_greedy_policy.cpp
          test_softmax_policy.cpp test_uniform_policy.cpp test_sarsa_lambda.cpp
          test_sarsa_lambda_tabular.cpp
          test_sarsa_lambda_convergence.cpp
  # The convergence tests measure the learned policy's value with rmdp::eval.
  DEPENDS rmdp::learn rmdp::eval rmdp::gridworld)
