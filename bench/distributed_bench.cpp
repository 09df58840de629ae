// One solve over several MPI processes: the residual with its halo exchange, per process.
//
//   mpirun -n P bench_distributed [--level 1] [--evaluations 20] [--mach 2.49] [--alpha-deg 5]
//
// Every process builds the level-L Basic Finner mesh, takes its part (two halo layers,
// dynstab::distributed::DistributedMesh), and times `--evaluations` rounds of halo exchange
// plus residual evaluation on one thread (after one untimed round). Rank 0 prints, per
// process: own cells, halo cells, the exchange and residual times per round, and the bytes
// held (mesh, residual work arrays, one state) per own cell; then the slowest process's time
// per round, which bounds a step. Efficiency against one process: run it with -n 1 and -n 2
// side by side (bench/distributed_scaling.sh).
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "dynstab/distributed/distributed.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/solver/parallel.hpp"
#include "dynstab/solver/residual.hpp"

int main(int argc, char** argv) {
  using namespace dynstab;
  using Clock = std::chrono::steady_clock;
  MPI_Init(&argc, &argv);
  int level = 1, evaluations = 20;
  double mach = 2.49, alpha_deg = 5.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "%s needs a value\n", a.c_str()), std::exit(2), ""); };
    if (a == "--level") level = std::atoi(next());
    else if (a == "--evaluations") evaluations = std::atoi(next());
    else if (a == "--mach") mach = std::atof(next());
    else if (a == "--alpha-deg") alpha_deg = std::atof(next());
    else {
      std::fprintf(stderr, "usage: bench_distributed [--level L] [--evaluations N] [--mach M] [--alpha-deg A]\n");
      return 2;
    }
  }
  solver::set_threads(1);
  const distributed::Communicator comm;
  mesher::MeshConfig mc;
  mc.level = level;
  const auto t_mesh = Clock::now();
  const mesh::UnstructuredMesh whole = mesher::build_mesh(geometry::GeometryConfig{}, mc).mesh;
  const auto t_part = Clock::now();
  const distributed::DistributedMesh dm(whole, comm);
  const double mesh_s = std::chrono::duration<double>(t_part - t_mesh).count();
  const double part_s = std::chrono::duration<double>(Clock::now() - t_part).count();

  const solver::FreeStream fs{mach, solver::Gas{1.4}};
  const solver::RigidFrame frame =
      solver::RigidFrame::attitude(alpha_deg * std::numbers::pi / 180.0, 0.0, Eigen::Vector3d(5.5, 0, 0));
  solver::Residual residual(dm.fv(), fs, solver::Scheme{});
  solver::State u = solver::uniform_state(dm.fv().n_cells, fs.inertial(), fs.gas), dudt(dm.fv().n_cells);
  dm.exchange(u);
  residual.evaluate(u, frame, dudt);  // untimed: first touch of every array
  double exchange_s = 0.0, residual_s = 0.0;
  MPI_Barrier(comm.comm());
  const auto t_all = Clock::now();
  for (int k = 0; k < evaluations; ++k) {
    const auto t0 = Clock::now();
    dm.exchange(u);
    const auto t1 = Clock::now();
    residual.evaluate(u, frame, dudt);
    exchange_s += std::chrono::duration<double>(t1 - t0).count();
    residual_s += std::chrono::duration<double>(Clock::now() - t1).count();
  }
  MPI_Barrier(comm.comm());
  const double round_s = std::chrono::duration<double>(Clock::now() - t_all).count() / evaluations;

  long own = 0;
  for (solver::index_t i = 0; i < dm.fv().n_cells; ++i) own += dm.own(i);
  const double bytes = double(dm.fv().memory_bytes() + residual.memory_bytes() + u.memory_bytes());
  const double mine[] = {double(own), double(dm.fv().n_cells - own), exchange_s / evaluations,
                         residual_s / evaluations, bytes / double(own), double(dm.neighbours()), mesh_s, part_s};
  constexpr int n = sizeof mine / sizeof mine[0];
  std::vector<double> all(static_cast<std::size_t>(n * comm.size()));
  MPI_Gather(mine, n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, 0, comm.comm());
  if (comm.rank() == 0) {
    std::printf("bench_distributed: level %d (%d cells), M %.3g, alpha %.3g deg, %d processes, 1 thread each, %d rounds\n",
                level, whole.n_cells(), mach, alpha_deg, comm.size(), evaluations);
    std::printf("| rank | own cells | halo cells | halo/own | neighbours | exchange ms | residual ms | bytes per own cell | mesh s | partition s |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (int r = 0; r < comm.size(); ++r) {
      const double* x = &all[static_cast<std::size_t>(r * n)];
      std::printf("| %d | %.0f | %.0f | %.3f | %.0f | %.2f | %.2f | %.0f | %.1f | %.1f |\n", r, x[0], x[1], x[1] / x[0],
                  x[5], 1e3 * x[2], 1e3 * x[3], x[4], x[6], x[7]);
    }
    std::printf("slowest round (exchange + residual, all processes): %.2f ms = %.3f us per cell\n", 1e3 * round_s,
                1e6 * round_s / whole.n_cells() * comm.size());
  }
  MPI_Finalize();
  return 0;
}
