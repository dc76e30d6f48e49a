# Abstract policy records and files: round trips, binding to another task, bad files. The tests
# edit files as JSON, hence nlohmann_json here too.
rmdp_add_test(test_transfer
  SOURCES test_policy_record.cpp test_policy_file.cpp test_bind_past_policy.cpp
  DEPENDS rmdp::transfer rmdp::abstraction rmdp::learn rmdp::domain nlohmann_json::nlohmann_json)
