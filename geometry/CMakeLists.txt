# Geometry stage: parametric Basic Finner (Gmsh/OpenCASCADE), STL surface checked with CGAL.
add_library(dynstab_geometry
  src/config.cpp
  src/shape.cpp
  src/build.cpp
  src/stl.cpp
  src/surface_check.cpp
  src/geometry_json.cpp)
add_library(dynstab::geometry ALIAS dynstab_geometry)
target_include_directories(dynstab_geometry PUBLIC include)
target_link_libraries(dynstab_geometry PUBLIC dynstab::common
  PRIVATE dynstab_options Gmsh::gmsh CGAL::CGAL nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
