rmdp_add_test(test_domain
  SOURCES test_checker.cpp test_compiler.cpp test_prolog_text.cpp
  DEPENDS rmdp::domain)
