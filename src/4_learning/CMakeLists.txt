# Layer learning: algorithms over flat arrays; never Prolog, never files.

# Q functions, eligibility traces, policies, Sarsa(lambda) (Algorithm 1).
rmdp_add_library(learn LAYER learning
  SOURCES learn/q_function.cpp learn/eligibility_traces.cpp learn/greedy_policy.cpp
          learn/epsilon_greedy_policy.cpp learn/softmax_policy.cpp learn/sarsa_lambda.cpp
  DEPENDS rmdp::model Eigen3::Eigen)

# Exact V^pi and V*.
rmdp_add_library(eval LAYER learning
  SOURCES eval/policy_evaluation.cpp eval/value_iteration.cpp
  PEERS learn
  DEPENDS rmdp::model rmdp::learn Eigen3::Eigen)

# Abstract policy files (S2L-RL transfer): declared here until the learners own their past-policy
# type; its sources live with the applications.
rmdp_add_library(transfer LAYER learning
  SOURCES ../5_applications/transfer/policy_file.cpp
  PEERS learn
  DEPENDS rmdp::abstraction rmdp::learn
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)

# The learners over an abstraction: active and passive abstraction, S2L-RL (Algorithms 2-4).
rmdp_add_library(agents LAYER learning
  SOURCES agents/episode_statistics.cpp agents/policy_selector.cpp agents/passive_abstraction.cpp
          agents/active_abstraction.cpp agents/s2l_rl.cpp agents/evaluation.cpp
  PEERS learn eval transfer
  DEPENDS rmdp::model rmdp::learn rmdp::eval rmdp::abstraction rmdp::transfer)
