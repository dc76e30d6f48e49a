# The shipped domains (domains/*.rmdp with kb/*.pl) compiled and checked against C++ references.
rmdp_add_test(test_domains
  SOURCES test_domains.cpp
  DEPENDS rmdp::domain rmdp::eval rmdp::learn)

# The robot-navigation domain (domains/navigation.rmdp, .map, kb/navigation.pl).
rmdp_add_test(test_navigation
  SOURCES test_navigation.cpp test_navigation_learning.cpp
  DEPENDS rmdp::domain rmdp::abstraction rmdp::eval rmdp::navigation rmdp::experiment)
