# The shipped domains (domains/*.rmdp with kb/*.pl) compiled and checked against C++ references.
rmdp_add_test(test_domains
  SOURCES test_domains.cpp
  DEPENDS rmdp::domain rmdp::eval rmdp::learn)

# The robot-navigation domain (domains/navigation.rmdp, .map, kb/navigation.pl).
rmdp_add_test(test_navigation
  SOURCES test_navigation.cpp test_navigation_learning.cpp
  DEPENDS rmdp::domain rmdp::abstraction rmdp::eval rmdp::navigation rmdp::experiment)

# The PPDDL domains (domains/ppddl/): compiled through the PPDDL front end and compared, state by
# state, with reference models written in the tests; docs/ppddl.md's pddl blocks are their text.
rmdp_add_test(test_ppddl_domains
  SOURCES reference_mdp.cpp reference_compare.cpp test_triangle_tire.cpp test_exploding_blocks.cpp
    test_elevators.cpp test_ppddl_doc.cpp
  DEPENDS rmdp::ppddl rmdp::domain rmdp::eval)
