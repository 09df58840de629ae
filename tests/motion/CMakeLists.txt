dynstab_add_test(test_motion_kinematics LABELS unit
  SOURCES test_quaternion.cpp test_motion.cpp
  LIBS dynstab::motion)

add_library(dynstab_motion_test_meshes STATIC test_meshes.cpp)
target_include_directories(dynstab_motion_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dynstab_motion_test_meshes PUBLIC dynstab::mesh dynstab::io Eigen3::Eigen PRIVATE dynstab_options)

dynstab_add_test(test_motion_series LABELS unit
  SOURCES test_solution_series.cpp
  LIBS dynstab::motion dynstab_motion_test_meshes CGNS::cgns)

dynstab_add_test(test_motion_run LABELS verification
  SOURCES test_motion_run.cpp test_motion_resume.cpp one_thread.cpp
  LIBS dynstab::motion dynstab_motion_test_meshes CGNS::cgns)

# Moving-mesh overhead per step vs a fixed mesh (not a test; docs/theory.md has figures).
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE dynstab::motion dynstab_motion_test_meshes dynstab_options)
if(TARGET dynstab::mesher)
  target_link_libraries(bench_motion PRIVATE dynstab::mesher)
  target_compile_definitions(bench_motion PRIVATE DYNSTAB_BENCH_MESHER)
endif()

# The same checks on the mesher's level-0 Basic Finner, when the mesher is built.
if(TARGET dynstab::mesher)
  dynstab_add_test(test_motion_finner LABELS verification
    SOURCES test_motion_finner.cpp one_thread.cpp
    LIBS dynstab::motion dynstab::mesher CGNS::cgns)
endif()

# `dynstab solve` with motions, end to end (level-0 Basic Finner, a few steps per run), and
# scripts/paraview_view.py on such a run.
if(TARGET dynstab)
  dynstab_add_test(test_motion_command LABELS pipeline
    SOURCES test_motion_command.cpp test_paraview_script.cpp
    LIBS dynstab::solver)
  add_dependencies(test_motion_command dynstab)
endif()
