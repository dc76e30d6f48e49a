rmdp_add_test(test_kb
  SOURCES test_engine.cpp
  DEPENDS rmdp::kb)
