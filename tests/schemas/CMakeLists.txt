# The JSON Schemas of docs/schemas/ against the metaschema, and real outputs of the built programs
# on shipped domains against the schemas (python3-jsonschema); the σ numbering of every output of
# `rmdp abstract`.
find_package(Python3 COMPONENTS Interpreter REQUIRED)

add_test(NAME schemas.metaschema
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/validate_outputs.py"
    --source "${PROJECT_SOURCE_DIR}" --metaschema)

set(claims_args)
if(TARGET rmdp_navigation_claims)
  set(claims_args --claims "$<TARGET_FILE:rmdp_navigation_claims>")
endif()
# It checks the outputs against the schemas, which the sanitizers add nothing to: the unsanitized
# build runs it (7 s; 34 s under the sanitizers).
if(NOT RMDP_SANITIZE)
  add_test(NAME schemas.outputs
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/validate_outputs.py"
      --source "${PROJECT_SOURCE_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/outputs"
      --rmdp "$<TARGET_FILE:rmdp>" ${claims_args})
  set_tests_properties(schemas.outputs PROPERTIES LABELS schemas TIMEOUT 300)
endif()

add_test(NAME schemas.numbering
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/check_numbering.py"
    "$<TARGET_FILE:rmdp>" "${PROJECT_SOURCE_DIR}/domains/keys_doors.rmdp")

set_tests_properties(schemas.metaschema schemas.numbering
  PROPERTIES LABELS schemas TIMEOUT 300)
