rmdp_add_test(test_dsl
  SOURCES test_parser.cpp test_dsl_doc.cpp test_printer.cpp
  DEPENDS rmdp::dsl)
