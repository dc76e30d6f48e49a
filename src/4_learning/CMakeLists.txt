# Layer learning: algorithms over flat arrays; never Prolog, never files.

# Q functions, eligibility traces, policies, Sarsa(lambda) (Algorithm 1).
rmdp_add_library(learn LAYER learning
  SOURCES learn/q_function.cpp learn/eligibility_traces.cpp learn/greedy_policy.cpp
          learn/epsilon_greedy_policy.cpp learn/softmax_policy.cpp learn/sarsa_lambda.cpp
          learn/sarsa_lambda_tabular.cpp
  DEPENDS rmdp::model Eigen3::Eigen)

# Exact V^pi and V*.
rmdp_add_library(eval LAYER learning
  SOURCES eval/policy_evaluation.cpp eval/policy_evaluator.cpp eval/policy_system.cpp
          eval/value_iteration.cpp eval/goal_probability.cpp
  PEERS learn
  DEPENDS rmdp::model rmdp::learn Eigen3::Eigen)

# The learners over an abstraction: active and passive abstraction, S2L-RL and the past policies it
# reuses (Algorithms 2-4).
rmdp_add_library(agents LAYER learning
  SOURCES agents/episode_statistics.cpp agents/policy_selector.cpp agents/passive_abstraction.cpp
          agents/active_abstraction.cpp agents/past_policy.cpp agents/s2l_rl.cpp agents/evaluation.cpp
  PEERS learn eval
  DEPENDS rmdp::model rmdp::learn rmdp::eval rmdp::abstraction)
