
# The reproduction of the paper's Figures 1, 3 and 4 (docs/reproduction.md), the quick start's
# main example. The domain and the gnuplot scripts are found in the source tree by default.
rmdp_add_executable(rmdp_navigation_reproduction
  SOURCES navigation_reproduction.cpp
  DEPENDS rmdp_cli_support rmdp::experiment rmdp::transfer rmdp::domain rmdp::abstraction rmdp::navigation CLI11::CLI11
          nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(rmdp_navigation_reproduction PRIVATE
  RMDP_NAVIGATION_DOMAIN="${PROJECT_SOURCE_DIR}/domains/navigation.rmdp"
  RMDP_NAVIGATION_PLOT_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}")

# The paper's claims checked on the study folder that `rmdp run navigation.toml` writes
# (docs/reproduction.md), with the figures drawn by the gnuplot scripts of this folder.
rmdp_add_executable(rmdp_navigation_claims
  SOURCES navigation_claims.cpp navigation_analysis.cpp navigation_numbers.cpp navigation_study.cpp
  DEPENDS rmdp_cli_support rmdp::experiment rmdp::transfer rmdp::domain rmdp::abstraction
          rmdp::navigation CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(rmdp_navigation_claims PRIVATE
  RMDP_NAVIGATION_PLOT_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}")
