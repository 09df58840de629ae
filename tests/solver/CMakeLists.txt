# Solver tests: unit tests of the kernels, verification against exact solutions.
dynstab_add_test(test_solver_unit LABELS unit
  SOURCES one_thread.cpp test_flux.cpp test_fv_mesh.cpp test_run_loop.cpp test_part_residual.cpp
  LIBS dynstab::solver)
dynstab_add_test(test_solver_verification LABELS verification
  SOURCES one_thread.cpp test_freestream.cpp test_sod.cpp test_oblique_shock.cpp test_order.cpp test_conservation.cpp
  LIBS dynstab::solver)
dynstab_add_test(test_solver_stage LABELS pipeline
  SOURCES one_thread.cpp test_steady.cpp test_solve_command.cpp
  LIBS dynstab::solver CGNS::cgns)
add_dependencies(test_solver_stage dynstab)
# The conical nose against the Taylor–Maccoll solution (level-0 Basic Finner, two steady solves).
if(TARGET dynstab::mesher AND TARGET dynstab::implicit)
  dynstab_add_test(test_cone_pressure LABELS verification
    SOURCES one_thread.cpp test_cone_pressure.cpp
    LIBS dynstab::implicit dynstab::mesher)
endif()
