dynstab_add_test(test_pipeline LABELS pipeline
  SOURCES test_pipeline.cpp test_sweep.cpp test_cases.cpp test_output_estimate.cpp test_task_log.cpp test_slurm.cpp
    test_case_keys.cpp
  LIBS dynstab_app)

# A sweep end to end through the real solver (level 0, a few iterations per run).
dynstab_add_test(test_sweep_run LABELS pipeline
  SOURCES test_sweep_run.cpp
  LIBS dynstab::postproc)
add_dependencies(test_sweep_run dynstab)

# One transonic point (level 0, M 0.95) through the default methods: converged, and on the
# committed level-0 results.
dynstab_add_test(test_transonic_level0 LABELS pipeline TIMEOUT 900
  SOURCES test_transonic_level0.cpp
  LIBS dynstab::postproc)
add_dependencies(test_transonic_level0 dynstab)

# Malformed case files (seeded): each refused with exit status 2, naming its file and key,
# writing nothing; most in-process, a sample through the executable.
dynstab_add_test(test_case_fuzz LABELS unit
  SOURCES test_case_fuzz.cpp
  LIBS dynstab_app)
add_dependencies(test_case_fuzz dynstab)

# `dynstab slurm` on a real Slurm started by the test (munge, slurmctld, slurmd on this
# machine): a level-0 two-member sweep's summary equals `dynstab run`'s. Skipped (77) where
# Slurm is not installed or the test is not root.
add_test(NAME Slurm.SweepSummaryEqualsTheOneOfDynstabRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep.sh $<TARGET_FILE:dynstab>)
set_tests_properties(Slurm.SweepSummaryEqualsTheOneOfDynstabRun PROPERTIES
  LABELS pipeline TIMEOUT 900 SKIP_RETURN_CODE 77 PROCESSORS 2)

# `mpirun -n 2 dynstab run` of a level-0 case against `dynstab run`: the same derivatives
# table (within the solves' convergence tolerance), files written once, -j 2 as two groups of one process, -j 3 on two processes refused.
add_test(NAME MpiRun.TwoProcessesGiveTheSerialDerivativesTable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_pipeline.sh $<TARGET_FILE:dynstab> ${MPIEXEC_EXECUTABLE})
set_tests_properties(MpiRun.TwoProcessesGiveTheSerialDerivativesTable PROPERTIES
  LABELS pipeline TIMEOUT 900 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
