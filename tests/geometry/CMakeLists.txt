dynstab_add_test(test_geometry LABELS unit
  SOURCES test_config.cpp test_shape.cpp test_surface_check.cpp
  LIBS dynstab::geometry)
dynstab_add_test(test_geometry_build LABELS verification
  SOURCES test_build.cpp test_cli.cpp
  LIBS dynstab::geometry Gmsh::gmsh nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
add_dependencies(test_geometry_build dynstab)  # test_cli runs the executable
