# dynstab::mesh — the ground floor every stage shares: the mesh contract
# (dynstab/mesh.hpp); the one face topology and metrics builder (mesh_metrics.hpp) that the
# solver's finite-volume mesh and the quality report both use; the quality report
# (mesh_quality.hpp, checkMesh's definitions); the domain decomposition of the cells
# (mesh_partition.hpp, METIS). No file formats here (those are dynstab::io).
dynstab_library(mesh
  SOURCES src/mesh.cpp
          src/mesh_metrics.cpp
          src/mesh_quality.cpp
          src/mesh_partition.cpp
  PUBLIC dynstab::common Eigen3::Eigen
  PRIVATE METIS::metis nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
