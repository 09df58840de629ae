# Locate dynstab's dependencies (all from Debian 12 packages, see scripts/setup) and wrap
# the ones without CMake config files (Gmsh, CGNS) as imported targets.

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CGAL 5.5 REQUIRED)

# Gmsh SDK 4.8 ships neither a CMake nor a pkg-config file.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(Gmsh::gmsh UNKNOWN IMPORTED)
set_target_properties(Gmsh::gmsh PROPERTIES IMPORTED_LOCATION ${GMSH_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${GMSH_INCLUDE_DIR})

# CGNS 3.4 (serial HDF5 build), no CMake file either.
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY NAMES cgns REQUIRED)
add_library(CGNS::cgns UNKNOWN IMPORTED)
set_target_properties(CGNS::cgns PROPERTIES IMPORTED_LOCATION ${CGNS_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${CGNS_INCLUDE_DIR})

if(DYNSTAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
