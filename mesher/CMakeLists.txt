# dynstab::mesher — the CH-topology block mesher and the mesh stage (dynstab/mesher.hpp).
add_library(dynstab_mesher
  src/config.cpp
  src/distribution.cpp
  src/meridional.cpp
  src/azimuthal.cpp
  src/mesher.cpp
  src/stage.cpp)
add_library(dynstab::mesher ALIAS dynstab_mesher)
target_include_directories(dynstab_mesher PUBLIC include)
target_link_libraries(dynstab_mesher
  PUBLIC dynstab::mesh dynstab::io dynstab::geometry
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX dynstab_options)
