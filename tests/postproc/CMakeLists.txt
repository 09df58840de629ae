# Post-processing tests: synthetic load histories with known coefficients (fast, unit).
dynstab_add_test(test_postproc LABELS unit TIMEOUT 120
  SOURCES test_load_history.cpp test_harmonic.cpp test_rates.cpp test_transfer.cpp test_table.cpp test_components.cpp test_derive.cpp test_grid_convergence.cpp test_sweep_summary.cpp test_convergence_plot.cpp
  LIBS dynstab::postproc nlohmann_json::nlohmann_json)

# Example plots on synthetic data for docs/postproc.md (not a test).
add_executable(postproc_examples postproc_examples.cpp)
target_link_libraries(postproc_examples PRIVATE dynstab::postproc dynstab_options)
target_compile_definitions(postproc_examples PRIVATE DYNSTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The derive task of the executable (app/stage_derive.cpp).
if(TARGET dynstab_app)
  dynstab_add_test(test_stage_derive LABELS unit TIMEOUT 120
    SOURCES test_stage_derive.cpp
    LIBS dynstab_app)
endif()
