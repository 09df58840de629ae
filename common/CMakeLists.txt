add_library(dynstab_common
  src/case_file.cpp
  src/atomic_file.cpp
  src/manifest.cpp
  src/version.cpp)
add_library(dynstab::common ALIAS dynstab_common)
target_include_directories(dynstab_common PUBLIC include)
target_compile_definitions(dynstab_common PRIVATE DYNSTAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(dynstab_common PRIVATE PkgConfig::TOMLPP nlohmann_json::nlohmann_json
                      PUBLIC dynstab_options)
