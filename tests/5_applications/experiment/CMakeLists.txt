# Repeated runs of one agent on one task: seeds, threads, outputs.
rmdp_add_test(test_experiment
  SOURCES test_experiment.cpp
  DEPENDS rmdp::experiment rmdp::gridworld rmdp::domain)

# SLURM job arrays of a study: the scripts, and their submission through a fake sbatch.
rmdp_add_test(test_slurm_job
  SOURCES test_slurm_job.cpp
  DEPENDS rmdp::experiment)

# Studies: the output folder's store and the runner (resume, shards, threads, stops).
rmdp_add_test(test_run_store
  SOURCES test_run_store.cpp
  DEPENDS rmdp::experiment nlohmann_json::nlohmann_json)
rmdp_add_test(test_study_runner
  SOURCES test_study_runner.cpp
  DEPENDS rmdp::experiment rmdp::domain nlohmann_json::nlohmann_json)

# Estimates over runs, a study's output folder read back, and its report.
rmdp_add_test(test_stored_results
  SOURCES test_statistics.cpp test_stored_study.cpp test_report_groups.cpp test_tidy_csv.cpp
          test_curves.cpp test_transfer_matrix.cpp test_figures.cpp test_gnuplot.cpp test_graphviz.cpp
          test_report.cpp
  DEPENDS rmdp::experiment nlohmann_json::nlohmann_json)

# Experiment files: expansion, seeds, ids, transfer (sources by vary and grid point), overrides,
# diagnostics; the documented example.
rmdp_add_test(test_experiment_file
  SOURCES test_experiment_file.cpp test_transfer_sources.cpp test_study.cpp test_experiments_doc.cpp
  DEPENDS rmdp::experiment OpenSSL::Crypto nlohmann_json::nlohmann_json)
