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

include(DynstabImportedLibraries)
if(NOT TARGET Gmsh::gmsh)
  message(FATAL_ERROR "Gmsh SDK (gmsh.h, libgmsh) not found: install libgmsh-dev (scripts/setup)")
endif()
if(NOT TARGET CGNS::cgns)
  message(FATAL_ERROR "CGNS (cgnslib.h, libcgns) not found: install libcgns-dev (scripts/setup)")
endif()
if(NOT TARGET METIS::metis)
  message(FATAL_ERROR "METIS (metis.h, libmetis) not found: install libmetis-dev (scripts/setup)")
endif()

if(DYNSTAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
