# rmdp::navigation: the map reader, policies as arrows, the ASCII and gnuplot pictures.
rmdp_add_test(test_navigation_pictures
  SOURCES test_grid_map.cpp test_arrows.cpp test_render.cpp test_abstract_cells.cpp
  DEPENDS rmdp::navigation rmdp::domain rmdp::abstraction rmdp::eval rmdp::transfer)
