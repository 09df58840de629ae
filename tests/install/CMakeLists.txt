# The installed package: cmake --install into the build tree, then a program outside the
# tree (consumer/) built and run against it through find_package(dynstab CONFIG) and through
# pkg-config (install_and_consume.cmake).
include(GNUInstallDirs)
add_test(NAME InstallPackage.AProgramBuildsAndRunsAgainstItByCMakeAndByPkgConfig
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/tests_out/install
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DVERSION=${PROJECT_VERSION}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(InstallPackage.AProgramBuildsAndRunsAgainstItByCMakeAndByPkgConfig
                     PROPERTIES LABELS pipeline TIMEOUT 600)
