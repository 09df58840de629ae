add_library(dynstab_app STATIC case.cpp pipeline.cpp plan.cpp stage_geometry.cpp stage_derive.cpp
  stage_mesh.cpp stage_solve.cpp stage_motion.cpp stop_request.cpp task_log.cpp slurm.cpp mpi_run.cpp)
target_include_directories(dynstab_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dynstab_app PUBLIC dynstab::common dynstab::geometry dynstab::postproc Threads::Threads)
target_link_libraries(dynstab_app PUBLIC dynstab::mesher PRIVATE OpenMP::OpenMP_CXX)
target_link_libraries(dynstab_app PUBLIC dynstab::solver dynstab::motion dynstab::distributed)

add_executable(dynstab main.cpp)
target_link_libraries(dynstab PRIVATE dynstab_app CLI11::CLI11)
