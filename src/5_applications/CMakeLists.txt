# Layer applications: files, flags, processes and pictures, over the public APIs below.

# Abstract policy files (S2L-RL transfer): records, their JSON files, and their binding to a target
# task as the learners' past policies.
rmdp_add_library(transfer LAYER applications
  SOURCES transfer/policy_record.cpp transfer/policy_file.cpp transfer/bind_past_policy.cpp
  DEPENDS rmdp::abstraction rmdp::learn rmdp::agents
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)

# The navigation map read in C++, policies as arrows on it, and its pictures (ASCII; PNG/SVG drawn
# by the gnuplot program at run time, so no image library is linked).
rmdp_add_library(navigation LAYER applications
  SOURCES navigation/grid_map.cpp navigation/arrows.cpp navigation/abstract_cells.cpp
    navigation/render.cpp
  DEPENDS rmdp::model rmdp::abstraction rmdp::eval rmdp::agents)

# Repeated runs of one agent on one task, on J threads; studies read from experiment files, and
# run into output folders that persist every run.
rmdp_add_library(experiment LAYER applications PEERS transfer
  SOURCES experiment/experiment.cpp experiment/output.cpp
    experiment/experiment_file.cpp experiment/toml_reading.cpp experiment/overrides.cpp
    experiment/experiment_reading.cpp experiment/part_reading.cpp experiment/part_keys.cpp
    experiment/study_expansion.cpp experiment/transfer_sources.cpp experiment/resolved_json.cpp
    experiment/first_difference.cpp
    experiment/study.cpp experiment/sha256.cpp experiment/slurm_job.cpp
    experiment/statistics.cpp experiment/stored_study.cpp
    experiment/report.cpp experiment/report_groups.cpp experiment/tidy_csv.cpp
    experiment/curves.cpp experiment/report_summary.cpp experiment/transfer_matrix.cpp
    experiment/figures.cpp experiment/gnuplot.cpp experiment/graphviz.cpp
    experiment/run_store.cpp experiment/run_record.cpp experiment/study_runner.cpp
  DEPENDS rmdp::agents rmdp::domain rmdp::transfer
  PRIVATE_DEPENDS Threads::Threads Boost::headers $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
    tomlplusplus::tomlplusplus OpenSSL::Crypto)

add_subdirectory(cli)

# The Python module rmdp: a thin binding over the same public APIs the command line uses.
if(RMDP_PYTHON)
  add_subdirectory(python)
else()
  rmdp_declare_module(python LAYER applications PEERS "*")
endif()
