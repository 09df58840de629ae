# One solve over several MPI processes (explicit steps and the implicit steady solve against
# the serial solver): the same program under mpirun -n 1, 2 and 3
# (--oversubscribe: more processes than this machine's cores; Open MPI run as root needs
# the two OMPI_ALLOW_RUN_AS_ROOT variables).
add_executable(test_distributed test_distributed.cpp)
target_link_libraries(test_distributed PRIVATE dynstab::distributed dynstab::motion dynstab::mesher GTest::gtest dynstab_options)
target_include_directories(test_distributed PRIVATE ${PROJECT_SOURCE_DIR}/tests)
foreach(ranks 1 2 3)
  add_test(NAME Distributed.AgreesWithTheSerialSolver.ranks${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:test_distributed> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(Distributed.AgreesWithTheSerialSolver.ranks${ranks} PROPERTIES
    LABELS verification TIMEOUT 600 PROCESSORS ${ranks}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
