# Gmsh SDK 4.8, CGNS 3.4 and METIS 5.1 (Debian 12) ship neither a CMake nor a pkg-config
# file: finds each one's header and library and wraps them as the imported targets
# Gmsh::gmsh, CGNS::cgns (the serial HDF5 build) and METIS::metis. Read by the build (DynstabDependencies.cmake) and by the
# installed package (dynstabConfig.cmake), whose static libraries link them; a target that
# cannot be made is left undefined, for the caller to report.
if(NOT TARGET Gmsh::gmsh)
  find_path(GMSH_INCLUDE_DIR gmsh.h)
  find_library(GMSH_LIBRARY gmsh)
  if(GMSH_INCLUDE_DIR AND GMSH_LIBRARY)
    add_library(Gmsh::gmsh UNKNOWN IMPORTED)
    set_target_properties(Gmsh::gmsh PROPERTIES IMPORTED_LOCATION ${GMSH_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${GMSH_INCLUDE_DIR})
  endif()
endif()
if(NOT TARGET CGNS::cgns)
  find_path(CGNS_INCLUDE_DIR cgnslib.h)
  find_library(CGNS_LIBRARY NAMES cgns)
  if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
    add_library(CGNS::cgns UNKNOWN IMPORTED)
    set_target_properties(CGNS::cgns PROPERTIES IMPORTED_LOCATION ${CGNS_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${CGNS_INCLUDE_DIR})
  endif()
endif()
if(NOT TARGET METIS::metis)
  find_path(METIS_INCLUDE_DIR metis.h)
  find_library(METIS_LIBRARY NAMES metis)
  if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
    add_library(METIS::metis UNKNOWN IMPORTED)
    set_target_properties(METIS::metis PROPERTIES IMPORTED_LOCATION ${METIS_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${METIS_INCLUDE_DIR})
  endif()
endif()
