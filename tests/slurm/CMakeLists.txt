# A study on a real single-node SLURM cluster (docs/experiments.md, "SLURM"): the fixture
# slurm.cluster_start starts the private cluster of scripts/slurm_cluster.sh (munged, slurmctld
# and slurmd, state in the build folder), slurm.study submits a two-stage study as job arrays and
# compares the merged result with a one-process run byte for byte, slurm.cluster_stop stops the
# daemons whatever happened. Without root or without slurm-wlm and munge, the start and the study
# print "SKIP: ..." and exit 77, which CTest reports as skipped.

set(RMDP_SLURM_CLUSTER "${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh")
# Short: the munge socket path inside it must fit a Unix socket address (107 bytes).
set(RMDP_SLURM_STATE "${PROJECT_BINARY_DIR}/slurm-cluster")

add_test(NAME slurm.cluster_start COMMAND "${RMDP_SLURM_CLUSTER}" start --state "${RMDP_SLURM_STATE}")
set_tests_properties(slurm.cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster
  SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS slurm RESOURCE_LOCK slurm_cluster)

add_test(NAME slurm.study COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_study.sh"
  --rmdp "$<TARGET_FILE:rmdp>" --cluster "${RMDP_SLURM_CLUSTER}" --state "${RMDP_SLURM_STATE}"
  --domains "${PROJECT_SOURCE_DIR}/domains" --work "${CMAKE_CURRENT_BINARY_DIR}/study")
set_tests_properties(slurm.study PROPERTIES FIXTURES_REQUIRED slurm_cluster
  SKIP_RETURN_CODE 77 TIMEOUT 1200 LABELS slurm RESOURCE_LOCK slurm_cluster)

add_test(NAME slurm.cluster_stop COMMAND "${RMDP_SLURM_CLUSTER}" stop --state "${RMDP_SLURM_STATE}")
set_tests_properties(slurm.cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster
  TIMEOUT 120 LABELS slurm RESOURCE_LOCK slurm_cluster)
