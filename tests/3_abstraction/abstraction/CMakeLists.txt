# Abstract states and actions, partition verification, grounding, the abstract environment.
rmdp_add_test(test_abstraction
  SOURCES test_settings.cpp test_abstract_state.cpp test_paper_examples.cpp test_abstraction.cpp
          test_groundings.cpp test_verification.cpp test_abstract_environment.cpp
          test_domain_abstraction.cpp test_linked_actions.cpp
  DEPENDS rmdp::abstraction rmdp::learn rmdp::domain)
