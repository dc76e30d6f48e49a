# A separate project that uses an installed rmdp exactly as a user would.
# Built by ../run_consumer_test.cmake with CMAKE_PREFIX_PATH=<install prefix>.
cmake_minimum_required(VERSION 3.25)
project(rmdp_consumer LANGUAGES CXX)

find_package(rmdp 0.2 CONFIG REQUIRED)
message(STATUS "rmdp ${rmdp_VERSION} found in ${rmdp_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rmdp::model rmdp::learn rmdp::eval rmdp::gridworld)
target_compile_options(consumer PRIVATE -Wall -Wextra)

# Links every exported rmdp:: target, so that a dependency missing from rmdpConfig.cmake (a target
# named in the export that nothing defines) fails here, whichever module it belongs to.
get_directory_property(imported IMPORTED_TARGETS)
list(FILTER imported INCLUDE REGEX "^rmdp::")
message(STATUS "exported rmdp targets: ${imported}")
add_executable(consumer_link_all link_all.cpp)
target_link_libraries(consumer_link_all PRIVATE ${imported})
