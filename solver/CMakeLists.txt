# Solver stage and moving mesh / motions (in motion/).

# dynstab::solver — cell-centred KNP Euler finite volumes on a rigidly moving mesh.
dynstab_library(solver
  SOURCES src/parallel.cpp
          src/fv_mesh.cpp
          src/residual.cpp
          src/limiter_freeze.cpp
          src/time_integrator.cpp
          src/loads.cpp
          src/config.cpp
          src/output.cpp
          src/flow_reference.cpp
          src/run_loop.cpp
          src/steady.cpp
          src/state_file.cpp
  PUBLIC dynstab::common dynstab::mesh dynstab::io Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt/pow need not set errno in the kernels.
target_compile_options(dynstab_solver PRIVATE -fno-math-errno)

# Fast paths: implicit steady, dual time, rotating frame, time-spectral.
add_subdirectory(implicit)
# Rigid-body motions and the motion runs, by any of the methods.
add_subdirectory(motion)
# One solve over several MPI processes (Open MPI).
add_subdirectory(distributed)
