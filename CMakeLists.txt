cmake_minimum_required(VERSION 3.25)
project(dynstab VERSION 0.1.0 LANGUAGES CXX)

# dynstab: parametric finned projectile -> mesh -> moving-mesh Euler -> dynamic derivatives.
# One library per stage (common, geometry, mesher, solver, postproc), one executable;
# kinematics holds the prescribed motions that the solver and postproc share.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DYNSTAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DYNSTAB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DynstabDependencies)
include(DynstabWarnings)
include(DynstabLibrary)

add_subdirectory(common)
add_subdirectory(kinematics)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(mesher)
add_subdirectory(solver)
add_subdirectory(postproc)
add_subdirectory(app)

if(DYNSTAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)

# cmake --install: the executable, the libraries and their headers, the CMake and
# pkg-config packages (after every target is defined).
include(Install)
