# Mesh data I/O and quality (dynstab::mesh and dynstab::io).
# One label per executable: dynstab_add_test passes LABELS through gtest_discover_tests'
# PROPERTIES, where a second label would be taken as a property name.
dynstab_add_test(mesh_io_metrics_test
  LABELS unit
  SOURCES test_mesh_metrics.cpp test_mesh_quality.cpp test_mesh_partition.cpp
  LIBS dynstab::mesh dynstab::io nlohmann_json::nlohmann_json)

# File contracts: CGNS round trip, cgnscheck, VTK's vtkCGNSReader, OpenFOAM polyMesh.
dynstab_add_test(mesh_io_files_test
  LABELS verification
  SOURCES test_cgns_io.cpp test_polymesh.cpp
  LIBS dynstab::mesh dynstab::io CGNS::cgns nlohmann_json::nlohmann_json)
target_compile_definitions(mesh_io_files_test PRIVATE
  MESH_IO_VTK_PROBE="${CMAKE_CURRENT_SOURCE_DIR}/vtk_cgns_probe.py")

# Not a test: times build_faces / compute_quality / write_cgns on a large box
# (mesh_io_bench N → N³ cells; N = 136 gives the level-3 size, 2.5 M).
add_executable(mesh_io_bench bench_mesh_io.cpp)
target_link_libraries(mesh_io_bench PRIVATE dynstab::mesh dynstab::io dynstab_options)
