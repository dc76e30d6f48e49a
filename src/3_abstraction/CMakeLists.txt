# Layer abstraction: abstract states and actions over a task, their verification and grounding.
rmdp_add_library(abstraction LAYER abstraction
  SOURCES abstraction/settings.cpp
          # conjunctions with variables: the flat form, names, homomorphisms, canonical forms, cores
          abstraction/pattern.cpp abstraction/name_order.cpp abstraction/homomorphism.cpp
          abstraction/canonical.cpp abstraction/core.cpp abstraction/abstract_state.cpp
          # the abstraction map
          abstraction/links.cpp abstraction/state_builder.cpp abstraction/abstraction.cpp
          # the semantics: groundings of sigma and the partition check
          abstraction/grounder.cpp abstraction/membership.cpp abstraction/groundings.cpp
          abstraction/structural.cpp abstraction/verification.cpp
  DEPENDS rmdp::model)
