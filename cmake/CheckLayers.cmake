# The one-way dependency rule of the libraries (README, "The house"), checked on the sources:
# every #include "dynstab/..." of a library's files must name a header of the library itself
# or of a library below it. Run as a test:
#   cmake -DSOURCE_DIR=<tree> -P cmake/CheckLayers.cmake
# Fails (FATAL_ERROR) listing each offending file, line and header.
cmake_minimum_required(VERSION 3.25)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "CheckLayers: pass -DSOURCE_DIR=<source tree>")
endif()

# Library folder -> the folders it may include from (besides itself). Sub-libraries of a
# stage (solver/implicit, solver/motion) are part of their stage.
set(layers common kinematics mesh io geometry mesher solver postproc app)
set(allowed_common "")
set(allowed_kinematics common)
set(allowed_mesh common)
set(allowed_io common mesh)
set(allowed_geometry common)
set(allowed_mesher common mesh io geometry)
set(allowed_solver common kinematics mesh io)
set(allowed_postproc common kinematics io)
set(allowed_app common kinematics mesh io geometry mesher solver postproc)

# Which layer owns each public header: <layer>/**/include/dynstab/<header>.
foreach(layer IN LISTS layers)
  file(GLOB_RECURSE headers RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${layer}/*/dynstab/*.hpp
       ${SOURCE_DIR}/${layer}/*/dynstab/*/*.hpp)
  foreach(header IN LISTS headers)
    string(REGEX REPLACE "^.*/include/(dynstab/.*)$" "\\1" name ${header})
    if(DEFINED owner_${name})
      message(FATAL_ERROR "CheckLayers: ${name} is a header of both ${owner_${name}} and ${layer}")
    endif()
    set(owner_${name} ${layer})
  endforeach()
endforeach()

set(violations "")
foreach(layer IN LISTS layers)
  file(GLOB_RECURSE sources ${SOURCE_DIR}/${layer}/*.hpp ${SOURCE_DIR}/${layer}/*.cpp)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"dynstab/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*$" "\\1" name "${line}")
      if(NOT DEFINED owner_${name})
        continue()  # a generated or private header: not a layer's public interface
      endif()
      set(owner ${owner_${name}})
      if(owner STREQUAL layer OR owner IN_LIST allowed_${layer})
        continue()
      endif()
      file(RELATIVE_PATH shown ${SOURCE_DIR} ${source})
      list(JOIN allowed_${layer} ", " may)
      list(APPEND violations "${shown}: ${layer} includes ${name} (of ${owner}), but ${layer} may include only from: ${may}")
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(LENGTH violations n)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "CheckLayers: ${n} include(s) against the dependency rule:\n  ${text}")
endif()
list(JOIN layers ", " all)
message(STATUS "CheckLayers: every include of ${all} follows the dependency rule")
