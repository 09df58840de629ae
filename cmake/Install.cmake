# What `cmake --install` puts under the prefix: the dynstab executable, the stage libraries
# with their public headers (every */include/dynstab tree), the CMake package dynstab
# (dynstabConfig.cmake, its version file and the imported targets dynstab::<stage>) and the
# pkg-config file dynstab.pc. Included last from the top-level CMakeLists.txt, so that every
# target exists; the libraries' own CMakeLists.txt know nothing of it.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The libraries a program can build on, a library before those it uses (the link order of
# dynstab.pc); each is dynstab_<name> here and dynstab::<name> in the package.
set(DYNSTAB_INSTALLED_LIBRARIES motion implicit solver postproc kinematics mesher geometry io mesh common)
# Interface targets of the build alone: warning and sanitizer flags, and header-only targets
# whose folders the libraries' installed include folder already holds.
set(DYNSTAB_BUILD_ONLY_TARGETS dynstab_options)
set(DYNSTAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dynstab)

set(installed_targets "")
set(header_folders "")
foreach(name IN LISTS DYNSTAB_INSTALLED_LIBRARIES)
  set(target dynstab_${name})
  list(APPEND installed_targets ${target})
  # The headers need C++20, whatever standard the program itself is built with.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(${target} INTERFACE cxx_std_20)
  # Source-tree include folders serve the build; a program gets the installed include/.
  get_target_property(folders ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(build_folders "")
  foreach(folder IN LISTS folders)
    list(APPEND build_folders "$<BUILD_INTERFACE:${folder}>")
    file(REAL_PATH ${folder} folder)
    list(APPEND header_folders ${folder})
  endforeach()
  set_property(TARGET ${target} PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${build_folders})
  # Build-only targets, linked directly or (a static library's private link) as LINK_ONLY,
  # are left out of the package.
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT links)
    continue()
  endif()
  set(package_links "")
  foreach(link IN LISTS links)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" linked ${link})
    if(linked IN_LIST DYNSTAB_BUILD_ONLY_TARGETS)
      set(link "$<BUILD_INTERFACE:${link}>")
    endif()
    list(APPEND package_links ${link})
  endforeach()
  set_property(TARGET ${target} PROPERTY INTERFACE_LINK_LIBRARIES ${package_links})
endforeach()
foreach(target IN LISTS DYNSTAB_BUILD_ONLY_TARGETS)
  get_target_property(folders ${target} INTERFACE_INCLUDE_DIRECTORIES)
  foreach(folder IN LISTS folders)
    if(folder)
      file(REAL_PATH ${folder} folder)
      list(APPEND header_folders ${folder})
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES header_folders)

install(TARGETS dynstab ${installed_targets} EXPORT dynstabTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(folder IN LISTS header_folders)
  install(DIRECTORY ${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
endforeach()
install(EXPORT dynstabTargets NAMESPACE dynstab:: DESTINATION ${DYNSTAB_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dynstabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dynstabConfig.cmake
                              INSTALL_DESTINATION ${DYNSTAB_CMAKE_DIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dynstabConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dynstabConfig.cmake ${PROJECT_BINARY_DIR}/dynstabConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/DynstabImportedLibraries.cmake
        DESTINATION ${DYNSTAB_CMAKE_DIR})

# dynstab.pc finds the prefix from its own folder, so an install moved elsewhere, or made
# with `cmake --install --prefix`, still works.
file(RELATIVE_PATH DYNSTAB_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" DYNSTAB_PC_TO_PREFIX "${DYNSTAB_PC_TO_PREFIX}")
list(TRANSFORM DYNSTAB_INSTALLED_LIBRARIES PREPEND "-ldynstab_" OUTPUT_VARIABLE DYNSTAB_PC_LIBS)
list(JOIN DYNSTAB_PC_LIBS " " DYNSTAB_PC_LIBS)
configure_file(${PROJECT_SOURCE_DIR}/cmake/dynstab.pc.in ${PROJECT_BINARY_DIR}/dynstab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/dynstab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
