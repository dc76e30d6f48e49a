rmdp_add_test(test_kb
  SOURCES test_engine.cpp test_prepared_query.cpp test_state_query.cpp test_value.cpp
          test_symbol.cpp test_options.cpp
  DEPENDS rmdp::kb)

rmdp_add_test(test_kb_limits UNSANITIZED_CHECKS
  SOURCES test_engine_limits.cpp
  DEPENDS rmdp::kb)

rmdp_add_test(test_kb_sandbox UNSANITIZED_CHECKS
  SOURCES test_sandbox.cpp
  DEPENDS rmdp::kb)

rmdp_add_test(test_kb_parallel
  SOURCES test_parallel.cpp
  DEPENDS rmdp::kb Threads::Threads)

# Its own program: the test process must not start Prolog before forking the confined child.
rmdp_add_test(test_kb_parallel_confined UNSANITIZED_CHECKS
  SOURCES test_parallel_confined.cpp
  DEPENDS rmdp::kb rmdp::confinement)
