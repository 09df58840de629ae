# dynstab::meshio — the mesh data contract (dynstab/mesh.hpp): CGNS read/write, metrics and
# face topology (mesh_metrics.hpp), quality report (mesh_quality.hpp), OpenFOAM polyMesh
# export (polymesh.hpp). Used by the mesher and the solver.
add_library(dynstab_meshio
  src/mesh.cpp
  src/cgns_io.cpp
  src/mesh_metrics.cpp
  src/mesh_quality.cpp
  src/polymesh.cpp)
add_library(dynstab::meshio ALIAS dynstab_meshio)
target_include_directories(dynstab_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(dynstab_meshio
  PUBLIC dynstab::common Eigen3::Eigen
  PRIVATE CGNS::cgns nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX dynstab_options)
