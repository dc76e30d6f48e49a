# The library, one folder per layer, lowest first: each layer's modules use only lower layers (and
# the peers they name), which rmdp_add_library checks (cmake/RmdpTargets.cmake).
add_subdirectory(0_base)
add_subdirectory(1_model)
add_subdirectory(2_front_end)
add_subdirectory(3_abstraction)
add_subdirectory(4_learning)
add_subdirectory(5_applications)
rmdp_write_layer_table("${PROJECT_BINARY_DIR}/rmdp-layers.txt")
