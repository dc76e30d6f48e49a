rmdp_add_test(test_base
  SOURCES test_random.cpp test_atomic_file.cpp test_program.cpp
  DEPENDS rmdp::base)
