# Fast paths to the same derivatives: implicit steady solver, BDF2 dual time
# stepping, steady rotating frame, time-spectral; all on the solver's residual.
dynstab_library(implicit
  SOURCES src/cell_lines.cpp
          src/lusgs.cpp
          src/line_sweeps.cpp
          src/steady.cpp
          src/krylov.cpp
          src/dual_time.cpp
          src/rotating_frame.cpp
          src/time_spectral.cpp
  PUBLIC dynstab::solver dynstab::kinematics Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(dynstab_implicit PRIVATE -fno-math-errno)
