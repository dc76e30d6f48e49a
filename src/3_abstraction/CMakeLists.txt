# Layer abstraction: abstract states and actions over a task, their verification and grounding.
rmdp_add_library(abstraction LAYER abstraction
  SOURCES abstraction/settings.cpp abstraction/abstract_state.cpp abstraction/canonical.cpp
          abstraction/abstraction.cpp abstraction/verification.cpp
  DEPENDS rmdp::model)
