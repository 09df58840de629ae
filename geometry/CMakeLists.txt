# Geometry stage: parametric Basic Finner (Gmsh/OpenCASCADE), STL surface checked with CGAL.
dynstab_library(geometry
  SOURCES src/config.cpp
          src/shape.cpp
          src/build.cpp
          src/stl.cpp
          src/surface_check.cpp
          src/geometry_json.cpp
  PUBLIC dynstab::common
  PRIVATE Gmsh::gmsh CGAL::CGAL nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
