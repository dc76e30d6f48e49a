rmdp_add_library(core
  SOURCES core/vocabulary.cpp core/herbrand_base.cpp core/state_description.cpp
          core/tabular_rmdp.cpp core/tabular_environment.cpp
  DEPENDS Boost::headers)

rmdp_add_library(learn
  SOURCES learn/q_function.cpp learn/eligibility_traces.cpp learn/policies.cpp learn/sarsa_lambda.cpp
  DEPENDS rmdp::core Eigen3::Eigen)

rmdp_add_library(eval
  SOURCES eval/policy_evaluation.cpp eval/value_iteration.cpp
  DEPENDS rmdp::core rmdp::learn Eigen3::Eigen)

rmdp_add_library(gridworld
  SOURCES gridworld/gridworld.cpp
  DEPENDS rmdp::core)

rmdp_add_library(dsl
  SOURCES dsl/parser.cpp dsl/source.cpp dsl/ast.cpp dsl/files.cpp
  DEPENDS rmdp::core)
