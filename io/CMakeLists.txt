# dynstab::io — the ground floor's file formats: the mesh as CGNS (mesh_cgns.hpp, with the
# CgnsFile handle and the libcgns lock every CGNS writer uses, cgns_file.hpp), the OpenFOAM
# polyMesh export (polymesh.hpp) and the load history (forces.csv: its columns, reader and
# writer; load_history.hpp).
add_library(dynstab_io
  src/load_history.cpp
  src/mesh_cgns.cpp
  src/polymesh.cpp)
add_library(dynstab::io ALIAS dynstab_io)
target_include_directories(dynstab_io PUBLIC include)
target_link_libraries(dynstab_io
  PUBLIC dynstab::common dynstab::mesh
  PRIVATE CGNS::cgns nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX dynstab_options)
