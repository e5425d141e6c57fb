# Tests that need a batch system: labelled `cluster`, not run by `ctest -L 'unit|validation'`;
# skipped with a message when no Slurm controller answers (tests/cluster/slurm_localhost.sh).
add_test(NAME cluster.SweepSlurmMatchesLocal
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_slurm.sh $<TARGET_FILE:sphlab>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.SweepSlurmMatchesLocal PROPERTIES
  LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 600)
