rmdp_add_test(test_confinement UNSANITIZED_CHECKS
  SOURCES test_confinement.cpp
  DEPENDS rmdp::confinement Threads::Threads)
