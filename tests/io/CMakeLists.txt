# The load history (dynstab::io's forces.csv) as the solver records it.
dynstab_add_test(io_load_history_test LABELS unit TIMEOUT 120
  SOURCES test_load_history.cpp
  LIBS dynstab::io dynstab::solver)
# The residual history (residuals.csv), written and read back.
dynstab_add_test(io_residual_history_test LABELS unit
  SOURCES test_residual_history.cpp
  LIBS dynstab::io)
