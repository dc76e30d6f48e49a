
# The paper's Figures 1, 3 and 4 (docs/reproduction.md), the quick start's main example: the study
# is navigation.toml, run by `rmdp run`; this program checks the paper's claims on its output
# folder and draws the figures. The gnuplot scripts are found beside the program's shipped data
# when it is installed (cmake/RmdpData.cmake), in the source tree otherwise.
rmdp_add_executable(rmdp_navigation_claims
  SOURCES navigation_claims.cpp navigation_analysis.cpp navigation_numbers.cpp navigation_study.cpp
          navigation_series.cpp navigation_variants.cpp navigation_fragments.cpp
          navigation_overview.cpp
  DEPENDS rmdp_cli_support rmdp::experiment rmdp::transfer rmdp::domain rmdp::dsl rmdp::abstraction
          rmdp::navigation CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(rmdp_navigation_claims PRIVATE
  RMDP_NAVIGATION_PLOT_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}")
if(RMDP_INSTALL)
  install(TARGETS rmdp_navigation_claims RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
