# Active and passive abstraction, S2L-RL, policy selection, exact values of learned policies.
rmdp_add_test(test_agents
  SOURCES test_policy_selector.cpp test_past_policy.cpp test_learners.cpp test_s2l_rl.cpp test_navigation_learning.cpp
  DEPENDS rmdp::experiment rmdp::gridworld rmdp::domain)
