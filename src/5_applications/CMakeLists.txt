# Layer applications: files, flags, processes and pictures, over the public APIs below.

# The navigation map read in C++, policies as arrows on it, and its pictures (ASCII; PNG/SVG drawn
# by the gnuplot program at run time, so no image library is linked).
rmdp_add_library(navigation LAYER applications
  SOURCES navigation/grid_map.cpp navigation/arrows.cpp navigation/render.cpp
  DEPENDS rmdp::model rmdp::abstraction rmdp::eval rmdp::transfer
  PRIVATE_DEPENDS rmdp::agents)

# Repeated runs of one agent on one task, on J threads.
rmdp_add_library(experiment LAYER applications
  SOURCES experiment/experiment.cpp experiment/output.cpp
  DEPENDS rmdp::agents rmdp::transfer
  PRIVATE_DEPENDS Threads::Threads $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

add_subdirectory(cli)
