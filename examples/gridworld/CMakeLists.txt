
rmdp_add_executable(rmdp_gridworld_example
  SOURCES gridworld_example.cpp
  DEPENDS rmdp::learn rmdp::eval rmdp::gridworld CLI11::CLI11)
