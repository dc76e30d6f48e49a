rmdp_add_test(test_domain
  SOURCES test_domain.cpp test_checker.cpp test_compiler.cpp test_prolog_text.cpp test_task_codec.cpp
          test_action_rewards.cpp test_effect_evaluation.cpp test_terminal_states.cpp
          test_parallel_search.cpp test_state_space.cpp
  DEPENDS rmdp::domain)

# Its own program: the confined compile needs a process that has not started Prolog.
rmdp_add_test(test_confined_compile UNSANITIZED_CHECKS
  SOURCES test_confined_compile.cpp
  DEPENDS rmdp::domain rmdp::confinement)

# Its own program for the same reason: load_task is confined by default.
rmdp_add_test(test_load_task
  SOURCES test_load_task.cpp
  DEPENDS rmdp::domain)
