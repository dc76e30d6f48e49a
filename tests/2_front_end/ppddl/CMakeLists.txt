rmdp_add_test(test_ppddl
  SOURCES test_ppddl.cpp test_lowering.cpp test_errors.cpp
  DEPENDS rmdp::ppddl)

# Lowered domains through the DSL's checker and compiler (the embedded Prolog engine).
rmdp_add_test(test_ppddl_compile
  SOURCES test_compile.cpp
  DEPENDS rmdp::ppddl rmdp::domain)
