rmdp_add_test(test_domain
  SOURCES test_checker.cpp test_compiler.cpp test_task_codec.cpp
  DEPENDS rmdp::domain)
