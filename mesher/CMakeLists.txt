# Mesher stage (issue 3). mesher/io: the mesh data contract (dynstab/mesh.hpp) and its
# CGNS / OpenFOAM writers, quality metrics; mesher core: the CH-topology block mesher.
add_library(dynstab_mesh_headers INTERFACE)
target_include_directories(dynstab_mesh_headers INTERFACE include)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
