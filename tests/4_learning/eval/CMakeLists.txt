rmdp_add_test(test_eval
  SOURCES test_policy_evaluation.cpp test_value_iteration.cpp test_goal_probability.cpp
          test_terminal_states.cpp test_policy_evaluator.cpp
  DEPENDS rmdp::eval rmdp::gridworld)
