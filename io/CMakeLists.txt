# dynstab::io — the ground floor's file formats, and the one library that links libcgns:
# the mesh as CGNS (mesh_cgns.hpp), the solver's solution.cgns (solution_cgns.hpp) and the
# motion time series (series_cgns.hpp) with the nodes they share (cgns_nodes.hpp; the
# CgnsFile handle and libcgns lock of every CGNS reader and writer, src/cgns_file.hpp), the
# OpenFOAM polyMesh export (polymesh.hpp), the load history (forces.csv: its columns, reader
# and writer; load_history.hpp) and the residual history (residuals.csv; residual_history.hpp).
dynstab_library(io
  SOURCES src/cgns_nodes.cpp
          src/load_history.cpp
          src/mesh_cgns.cpp
          src/polymesh.cpp
          src/residual_history.cpp
          src/series_cgns.cpp
          src/solution_cgns.cpp
  PUBLIC dynstab::common dynstab::mesh
  PRIVATE CGNS::cgns nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
