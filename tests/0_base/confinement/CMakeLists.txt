rmdp_add_test(test_confinement
  SOURCES test_confinement.cpp
  DEPENDS rmdp::confinement Threads::Threads)
