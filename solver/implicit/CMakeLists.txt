# Fast paths to the same derivatives: implicit steady solver, BDF2 dual time
# stepping, steady rotating frame, time-spectral; all on the solver's residual.
add_library(dynstab_implicit
  src/cell_lines.cpp
  src/lusgs.cpp
  src/line_sweeps.cpp
  src/steady.cpp
  src/krylov.cpp
  src/dual_time.cpp
  src/rotating_frame.cpp
  src/time_spectral.cpp)
add_library(dynstab::implicit ALIAS dynstab_implicit)
target_include_directories(dynstab_implicit PUBLIC include)
target_link_libraries(dynstab_implicit
  PUBLIC dynstab::solver dynstab::kinematics Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX dynstab_options)
target_compile_options(dynstab_implicit PRIVATE -fno-math-errno)
