# Solver stage (issue 4) and moving mesh / motions (issue 5, in motion/).
add_library(dynstab_solver_headers INTERFACE)
target_include_directories(dynstab_solver_headers INTERFACE include)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/motion/CMakeLists.txt)
  add_subdirectory(motion)
endif()
