# Benchmarks (not tests): each prints its figures; see bench/README.md.

# Solver residual throughput: bench_solver [--mesh mesh.cgns | --box NX NY NZ].
add_executable(bench_solver solver_bench.cpp)
target_include_directories(bench_solver PRIVATE ${PROJECT_SOURCE_DIR}/tests/solver)
target_link_libraries(bench_solver PRIVATE dynstab::solver dynstab_options)
if(TARGET dynstab::io)
  target_link_libraries(bench_solver PRIVATE dynstab::io)
  target_compile_definitions(bench_solver PRIVATE DYNSTAB_BENCH_MESHIO)
endif()

# Domain decomposition on paper: METIS parts of the level meshes, their halos and messages,
# and the cluster efficiency they imply: bench_partition [--levels ...] [--parts ...].
if(TARGET dynstab::mesher)
  add_executable(bench_partition partition_bench.cpp)
  target_link_libraries(bench_partition PRIVATE dynstab::mesher dynstab::mesh dynstab_options)
endif()

# Mesh generation time and peak memory per level: bench_mesher [--quality] [LEVEL ...].
if(TARGET dynstab::mesher)
  add_executable(bench_mesher mesher_bench.cpp)
  target_link_libraries(bench_mesher PRIVATE dynstab::mesher dynstab_options)
endif()

# Wall time to Cmq + Cmad and Clp, explicit vs the fast paths: bench_implicit --help.
if(TARGET dynstab::motion AND TARGET dynstab::mesher)
  add_executable(bench_implicit implicit_bench.cpp)
  target_link_libraries(bench_implicit PRIVATE dynstab::motion dynstab::mesher dynstab_options)
endif()
# dynstab's half of the side-by-side run with rhoCentralFoam (bench/solver_vs_rhocentralfoam.sh).
add_executable(bench_solver_fixed_dt solver_fixed_dt.cpp)
target_link_libraries(bench_solver_fixed_dt PRIVATE dynstab::solver dynstab_options)

# One solve over several MPI processes, the residual and halo exchange per process:
# mpirun -n P bench_distributed [--level L] (bench/distributed_scaling.sh runs 1 and 2).
if(TARGET dynstab::distributed AND TARGET dynstab::mesher)
  add_executable(bench_distributed distributed_bench.cpp)
  target_link_libraries(bench_distributed PRIVATE dynstab::distributed dynstab::mesher dynstab_options)
endif()
