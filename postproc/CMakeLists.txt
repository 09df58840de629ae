# Post-processing stage (issue 6): load histories -> stability derivatives, tables, plots.
# Pure functions of saved data; reads the solver's file contract (load_history.hpp) only.
add_library(dynstab_postproc
  src/signal.cpp
  src/load_history.cpp
  src/harmonic.cpp
  src/rates.cpp
  src/transfer.cpp
  src/table.cpp
  src/plots.cpp
  src/report.cpp
  src/derive.cpp)
add_library(dynstab::postproc ALIAS dynstab_postproc)
target_include_directories(dynstab_postproc PUBLIC include)
if(TARGET dynstab_solver_headers)
  target_link_libraries(dynstab_postproc PUBLIC dynstab_solver_headers)
else()
  target_include_directories(dynstab_postproc PUBLIC ${PROJECT_SOURCE_DIR}/solver/include)
endif()
target_link_libraries(dynstab_postproc
  PUBLIC dynstab::common
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json dynstab_options)
# Reference data copied from shared/refdata (see refdata/README.md), for plots and docs.
set(DYNSTAB_REFDATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/refdata CACHE INTERNAL "")
