# Rigid-body moving mesh and prescribed motions (paper §2.4, Chapter 3).
dynstab_library(motion
  SOURCES src/quaternion.cpp
          src/motion.cpp
          src/solution_series.cpp
          src/run_recorder.cpp
          src/checkpoint.cpp
          src/motion_run.cpp
          src/fast_runs.cpp
  PUBLIC dynstab::common dynstab::mesh dynstab::io dynstab::solver dynstab::implicit dynstab::kinematics Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX)
