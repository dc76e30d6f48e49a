# Active and passive abstraction, S2L-RL, policy selection, exact values of learned policies.
rmdp_add_test(test_agents
  SOURCES test_policy_selector.cpp test_past_policy.cpp test_s2l_rl.cpp test_active_abstraction.cpp
          test_evaluation.cpp
  DEPENDS rmdp::agents rmdp::gridworld rmdp::domain)
