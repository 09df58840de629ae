# dynstab::mesher — the CH-topology block mesher and the mesh stage (dynstab/mesher.hpp).
dynstab_library(mesher
  SOURCES src/config.cpp
          src/distribution.cpp
          src/meridional.cpp
          src/azimuthal.cpp
          src/mesher.cpp
          src/stage.cpp
  PUBLIC dynstab::mesh dynstab::io dynstab::geometry
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
