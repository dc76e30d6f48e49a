rmdp_add_test(test_base
  SOURCES test_random.cpp test_atomic_file.cpp test_version.cpp
  DEPENDS rmdp::base)
target_compile_definitions(test_base PRIVATE RMDP_PROJECT_VERSION="${PROJECT_VERSION}")
