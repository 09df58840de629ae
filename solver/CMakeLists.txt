# Solver stage and moving mesh / motions (in motion/).

# dynstab::solver — cell-centred KNP Euler finite volumes on a rigidly moving mesh.
add_library(dynstab_solver
  src/parallel.cpp
  src/fv_mesh.cpp
  src/residual.cpp
  src/time_integrator.cpp
  src/loads.cpp
  src/config.cpp
  src/output.cpp
  src/flow_reference.cpp
  src/steady.cpp
  src/state_file.cpp)
add_library(dynstab::solver ALIAS dynstab_solver)
target_include_directories(dynstab_solver PUBLIC include)
target_link_libraries(dynstab_solver
  PUBLIC dynstab::common dynstab::mesh dynstab::io Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE dynstab_options)
# sqrt/pow need not set errno in the kernels.
target_compile_options(dynstab_solver PRIVATE -fno-math-errno)

# Fast paths: implicit steady, dual time, rotating frame, time-spectral.
add_subdirectory(implicit)
# Rigid-body motions and the motion runs, by any of the methods.
add_subdirectory(motion)
