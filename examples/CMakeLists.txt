# Example programs: the README quick start (navigation: the paper's experiments), the grid world,
# and the program docs/embedding.md walks through (embedding). Each one is also a test.

add_subdirectory(navigation)
add_subdirectory(gridworld)
add_subdirectory(embedding)

# The top level calls enable_testing() before adding this directory when RMDP_BUILD_TESTS is on.
if(RMDP_BUILD_TESTS)
  # Learns a user-written Environment and fails unless the greedy policy is the optimal one.
  add_test(NAME example.embedding COMMAND rmdp_embedding_example)
  # The code docs/embedding.md quotes must still be the example's.
  add_test(NAME example.embedding_doc
    COMMAND "${CMAKE_COMMAND}" "-DDOC=${PROJECT_SOURCE_DIR}/docs/embedding.md"
      "-DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/embedding/embedding_example.cpp"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/embedding/check_doc_sync.cmake")
  # A short run; fails on any error, or if the greedy policy reaches less than 40% of V*. After 300
  # episodes the default seed reaches 0.62 and seeds 1-40 all lie in [0.53, 0.80]; the initial
  # (uniformly tied) greedy policy is at 0.10.
  add_test(NAME example.gridworld
    COMMAND rmdp_gridworld_example --episodes 300 --eval-every 100 --require-ratio 0.4)
  set_tests_properties(example.embedding example.embedding_doc example.gridworld PROPERTIES TIMEOUT 120 LABELS example)
endif()
