rmdp_add_test(test_gridworld
  SOURCES test_gridworld.cpp
  DEPENDS rmdp::gridworld)
