# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DLIBDIR=lib -DVERSION=x.y.z
#       -DGENERATOR=Ninja -DCXX=c++ -P install_and_consume.cmake
#
# Installs the build tree into WORK_DIR/prefix, checks what is there, then builds and runs the
# consumer program against it twice: configured by CMake with find_package(dynstab CONFIG
# REQUIRED), and compiled by hand with `pkg-config --cflags --libs dynstab`. Each step that
# fails stops the script with its output (the test fails).
cmake_minimum_required(VERSION 3.25)

# Runs a command; stops with its output unless it exits 0. The output goes to `out_var`.
function(run_step what out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}")
  endif()
  message(STATUS "${what}: ok")
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "not installed: ${path}")
  endif()
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# 1. The install: executable, libraries, headers, the two package files.
run_step("cmake --install" out ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/dynstab
             ${LIBDIR}/libdynstab_common.a ${LIBDIR}/libdynstab_mesher.a ${LIBDIR}/libdynstab_motion.a
             include/dynstab/mesher.hpp include/dynstab/solver/flux.hpp include/dynstab/implicit/implicit.hpp
             ${LIBDIR}/cmake/dynstab/dynstabConfig.cmake ${LIBDIR}/cmake/dynstab/dynstabConfigVersion.cmake
             ${LIBDIR}/pkgconfig/dynstab.pc)
  expect_file(${prefix}/${file})
endforeach()
run_step("installed dynstab --version" out ${prefix}/bin/dynstab --version)
if(NOT out MATCHES "${VERSION}")
  message(FATAL_ERROR "dynstab --version does not give ${VERSION}:\n${out}")
endif()

# 2. CMake: find_package from the prefix only (no package registry), then build and run.
set(cmake_build ${WORK_DIR}/cmake)
run_step("configure the consumer" out ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${cmake_build} -G ${GENERATOR}
         -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
         -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS ${cmake_build}/CMakeCache.txt found REGEX "^dynstab_DIR:")
if(NOT found STREQUAL "dynstab_DIR:PATH=${prefix}/${LIBDIR}/cmake/dynstab")
  message(FATAL_ERROR "find_package(dynstab) found another package: ${found}")
endif()
run_step("build the consumer" out ${CMAKE_COMMAND} --build ${cmake_build})
run_step("run the consumer (CMake)" out ${cmake_build}/consumer)
message(STATUS "${out}")

# 3. pkg-config: the flags point into the prefix and build the same program.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
run_step("pkg-config --cflags --libs dynstab" flags ${PKG_CONFIG} --cflags --libs dynstab)
string(STRIP "${flags}" flags)
message(STATUS "pkg-config: ${flags}")
separate_arguments(flags UNIX_COMMAND "${flags}")
file(REAL_PATH ${prefix} prefix_real)
set(include_ok FALSE)
set(libdir_ok FALSE)
foreach(flag IN LISTS flags)
  if(flag MATCHES "^-I(.*)")
    file(REAL_PATH ${CMAKE_MATCH_1} folder)
    if(folder STREQUAL "${prefix_real}/include")
      set(include_ok TRUE)
    endif()
  elseif(flag MATCHES "^-L(.*)")
    file(REAL_PATH ${CMAKE_MATCH_1} folder)
    if(folder STREQUAL "${prefix_real}/${LIBDIR}")
      set(libdir_ok TRUE)
    endif()
  endif()
endforeach()
if(NOT include_ok OR NOT libdir_ok OR NOT "-ldynstab_common" IN_LIST flags)
  message(FATAL_ERROR "pkg-config's flags do not name ${prefix}/include, ${prefix}/${LIBDIR} and -ldynstab_common: ${flags}")
endif()
run_step("compile the consumer with pkg-config's flags" out
         ${CXX} -std=c++20 -O1 ${CONSUMER_DIR}/main.cpp ${flags} -o ${WORK_DIR}/consumer_pkgconfig)
run_step("run the consumer (pkg-config)" out ${WORK_DIR}/consumer_pkgconfig)
message(STATUS "${out}")
