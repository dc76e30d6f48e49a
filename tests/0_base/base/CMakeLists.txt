rmdp_add_test(test_base
  SOURCES test_random.cpp test_atomic_file.cpp test_program.cpp test_version.cpp
  DEPENDS rmdp::base)
if(TARGET test_base)  # not built when RMDP_UNIT_TESTS is UNSANITIZED
  target_compile_definitions(test_base PRIVATE RMDP_PROJECT_VERSION="${PROJECT_VERSION}")
endif()
