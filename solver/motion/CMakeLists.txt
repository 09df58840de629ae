# Rigid-body moving mesh and prescribed motions (paper §2.4, Chapter 3).
add_library(dynstab_motion
  src/quaternion.cpp
  src/motion.cpp
  src/solution_series.cpp
  src/run_recorder.cpp
  src/checkpoint.cpp
  src/motion_run.cpp
  src/fast_runs.cpp)
add_library(dynstab::motion ALIAS dynstab_motion)
target_include_directories(dynstab_motion PUBLIC include)
target_link_libraries(dynstab_motion PUBLIC dynstab::common dynstab::mesh dynstab::io dynstab::solver dynstab::implicit dynstab::kinematics Eigen3::Eigen
                      PRIVATE OpenMP::OpenMP_CXX dynstab_options)
