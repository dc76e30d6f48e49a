# Layer model: the relational MDP as data (vocabulary, Herbrand base, state descriptions, the
# tabular RMDP, environments, the plain task a front end produces).
rmdp_add_library(model LAYER model
  SOURCES model/vocabulary.cpp model/herbrand_base.cpp model/state_description.cpp
          model/tabular_rmdp.cpp model/tabular_environment.cpp
  DEPENDS rmdp::base Boost::headers)
