# Gmsh SDK 4.8, CGNS 3.4 and METIS 5.1 (Debian 12) ship neither a CMake nor a pkg-config
# file: finds each one's header and library and wraps them as the imported targets
# Gmsh::gmsh, CGNS::cgns (the serial HDF5 build) and METIS::metis. Read by the build
# (DynstabDependencies.cmake) and by the installed package (dynstabConfig.cmake), whose static
# libraries link them; a target that cannot be made is left undefined, for the caller to report.

# dynstab_import_library(<prefix> <target> <header> <library names...>): the imported target
# for a library found by its header and file (cached as <prefix>_INCLUDE_DIR and
# <prefix>_LIBRARY), unless it exists already or is not there.
function(dynstab_import_library id target header)
  if(TARGET ${target})
    return()
  endif()
  find_path(${id}_INCLUDE_DIR ${header})
  find_library(${id}_LIBRARY NAMES ${ARGN})
  if(${id}_INCLUDE_DIR AND ${id}_LIBRARY)
    add_library(${target} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(${target} PROPERTIES IMPORTED_LOCATION ${${id}_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${${id}_INCLUDE_DIR})
  endif()
endfunction()

dynstab_import_library(GMSH Gmsh::gmsh gmsh.h gmsh)
dynstab_import_library(CGNS CGNS::cgns cgnslib.h cgns)
dynstab_import_library(METIS METIS::metis metis.h metis)
