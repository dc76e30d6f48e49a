rmdp_add_test(test_dsl
  SOURCES test_parser.cpp
  DEPENDS rmdp::dsl)
