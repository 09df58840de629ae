# Post-processing stage: load histories -> stability derivatives, tables, plots.
# Pure functions of saved data; reads the load-history contract of dynstab::io only, and
# describes the motions by dynstab::kinematics.
dynstab_library(postproc
  SOURCES src/signal.cpp
          src/load_history.cpp
          src/harmonic.cpp
          src/rates.cpp
          src/transfer.cpp
          src/table.cpp
          src/plots.cpp
          src/report.cpp
          src/derive.cpp
          src/grid_convergence.cpp
          src/sweep_summary.cpp
  PUBLIC dynstab::common dynstab::kinematics dynstab::io
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
# The published reference tables (data/reference/, with their citations in its README),
# compiled in so that the executable compares with them wherever it runs.
set(DYNSTAB_REFERENCE_DIR ${PROJECT_SOURCE_DIR}/data/reference CACHE INTERNAL "")
file(GLOB DYNSTAB_REFERENCE_CSVS CONFIGURE_DEPENDS ${DYNSTAB_REFERENCE_DIR}/*.csv)
set(DYNSTAB_REFERENCE_CPP ${CMAKE_CURRENT_BINARY_DIR}/reference_tables.cpp)
add_custom_command(OUTPUT ${DYNSTAB_REFERENCE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DYNSTAB_REFERENCE_CPP} -DDIR=${DYNSTAB_REFERENCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedReferenceTables.cmake
  DEPENDS ${DYNSTAB_REFERENCE_CSVS} ${PROJECT_SOURCE_DIR}/cmake/EmbedReferenceTables.cmake
  COMMENT "Embedding data/reference/*.csv")
target_sources(dynstab_postproc PRIVATE ${DYNSTAB_REFERENCE_CPP})
