dynstab_add_test(test_motion_kinematics LABELS unit
  SOURCES test_quaternion.cpp test_motion.cpp
  LIBS dynstab::motion)

add_library(dynstab_motion_test_meshes STATIC test_meshes.cpp)
target_include_directories(dynstab_motion_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dynstab_motion_test_meshes PUBLIC dynstab::meshio Eigen3::Eigen PRIVATE dynstab_options)

dynstab_add_test(test_motion_series LABELS unit
  SOURCES test_solution_series.cpp
  LIBS dynstab::motion dynstab_motion_test_meshes)

dynstab_add_test(test_motion_run LABELS verification
  SOURCES test_motion_run.cpp
  LIBS dynstab::motion dynstab_motion_test_meshes)
