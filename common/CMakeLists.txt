add_library(dynstab_common
  src/case_file.cpp
  src/case_schema.cpp
  src/atomic_file.cpp
  src/manifest.cpp
  src/version.cpp)
add_library(dynstab::common ALIAS dynstab_common)
target_include_directories(dynstab_common PUBLIC include)
target_compile_definitions(dynstab_common PRIVATE DYNSTAB_VERSION="${PROJECT_VERSION}")
# The git commit of the build, recorded beside the version in stored results.
set(DYNSTAB_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/commit.cpp)
add_custom_target(dynstab_commit
  COMMAND ${CMAKE_COMMAND} -DOUT=${DYNSTAB_COMMIT_CPP} -DSRC=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/WriteCommit.cmake
  BYPRODUCTS ${DYNSTAB_COMMIT_CPP}
  COMMENT "Reading the git commit")
target_sources(dynstab_common PRIVATE ${DYNSTAB_COMMIT_CPP})
add_dependencies(dynstab_common dynstab_commit)
target_link_libraries(dynstab_common PRIVATE PkgConfig::TOMLPP nlohmann_json::nlohmann_json
                      PUBLIC dynstab_options)
