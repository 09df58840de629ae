// Residual throughput of the solver: microseconds per cell per
// residual evaluation on 1 and 2 threads, the split over the recipe's steps, memory per
// cell and the parallel efficiency. Not a test: prints its figures.
//
//   bench_solver [--mesh mesh.cgns | --box NX NY NZ] [--evals N] [--limiter minmod]
//
// --as-given keeps the input cell order (default: reverse Cuthill–McKee).
// Without --mesh, a warped box of NX×NY×NZ hexes (default 68×68×68 ≈ 314 k cells) with far
// field all round, in a non-uniform supersonic state so that the limiters work.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <ctime>

#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/time_integrator.hpp"
#include "test_meshes.hpp"
#ifdef DYNSTAB_BENCH_MESHIO
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#endif

using namespace dynstab;
using namespace dynstab::solver;

namespace {

double peak_rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6));
  return 0;
}
double rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6));
  return 0;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  int nx = 68, ny = 68, nz = 68, evals = 20;
  std::string mesh_path;
  Limiter limiter = Limiter::minmod;
  CellOrdering ordering = CellOrdering::reverse_cuthill_mckee;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--box") && i + 3 < argc) {
      nx = std::atoi(argv[++i]), ny = std::atoi(argv[++i]), nz = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--evals") && i + 1 < argc) {
      evals = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--mesh") && i + 1 < argc) {
      mesh_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--as-given")) {
      ordering = CellOrdering::as_given;
    } else if (!std::strcmp(argv[i], "--limiter") && i + 1 < argc) {
      const std::string l = argv[++i];
      for (int k = 0; k < 5; ++k)
        if (l == limiter_names[k]) limiter = static_cast<Limiter>(k);
    } else {
      std::fprintf(stderr, "usage: bench_solver [--mesh mesh.cgns | --box NX NY NZ] [--evals N] [--limiter NAME] [--as-given]\n");
      return 2;
    }
  }
  const double rss0 = rss_kib();
  mesh::UnstructuredMesh um;
  std::string what;
  if (!mesh_path.empty()) {
#ifdef DYNSTAB_BENCH_MESHIO
    um = mesh::read_cgns(mesh_path);
    what = mesh_path;
#else
    std::fprintf(stderr, "bench_solver: built without dynstab::io, --mesh unavailable\n");
    return 2;
#endif
  } else {
    testing::BoxSpec s;
    s.nx = nx, s.ny = ny, s.nz = nz;
    s.map = testing::distorted_unit_box(0.05, 4.0, 4.0, 4.0);
    um = testing::box_mesh(s);
    what = "warped box " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
  }
  const auto t_build = std::chrono::steady_clock::now();
  const FvMesh mesh = build_fv_mesh(um, ordering);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();
  um = mesh::UnstructuredMesh();  // the solver keeps only its own arrays
  const index_t n = mesh.n_cells;

  // A smooth non-uniform supersonic state (limiters active, no bad states).
  const FreeStream fs{2.0, Gas{1.4}};
  State u(n);
  for (index_t c = 0; c < n; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    const double x = mesh.cx[i], y = mesh.cy[i], z = mesh.cz[i];
    const double rho = 1.0 + 0.2 * std::sin(2.1 * x) * std::cos(1.7 * y) + 0.1 * std::sin(5 * z);
    const double p = (1.0 + 0.3 * std::cos(1.3 * x + 0.7 * z)) / 1.4;
    u.set(c, Primitive{rho, 2.0 + 0.3 * std::sin(y), 0.2 * std::cos(x), 0.1 * std::sin(3 * z), p}, fs.gas);
  }
  Residual residual(mesh, fs, Scheme{FluxScheme::knp, limiter});
  State dudt(n);
  TimeIntegrator integrator(TimeScheme::euler);
  // One Euler step so the integrator's arrays exist (as in a run).
  residual.evaluate(u, RigidFrame{}, dudt);
  StepSize dt{0.0, {}};
  integrator.step(u, 0.0, dt, dudt, [](const State&, double, State&) {});

  const std::size_t bytes = mesh.memory_bytes() + u.memory_bytes() + dudt.memory_bytes() +
                            residual.memory_bytes() + integrator.memory_bytes();
  std::printf("mesh: %s, %d cells, %d faces (%d interior), built in %.2f s\n", what.c_str(), n, mesh.n_faces,
              mesh.n_interior_faces, build_s);
  std::printf("limiter %s, flux knp, fixed mesh\n", std::string(limiter_name(limiter)).c_str());
  std::printf("memory: solver arrays %.0f B/cell (mesh %.0f, state+rhs+backup %.0f, residual work %.0f); "
              "process RSS above start %.0f B/cell\n",
              double(bytes) / n, double(mesh.memory_bytes()) / n,
              double(u.memory_bytes() + dudt.memory_bytes() + integrator.memory_bytes()) / n,
              double(residual.memory_bytes()) / n, (rss_kib() - rss0) * 1024.0 / n);

  double us1 = 0;
  for (int threads : {1, 2}) {
    set_threads(threads);
    for (int moving = 0; moving < 2; ++moving) {
      RigidFrame frame;
      if (moving) frame.omega_body = Eigen::Vector3d(0.0, 0.01, 0.0);
      residual.evaluate(u, frame, dudt);  // warm-up
      residual.reset_timings();
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      for (int k = 0; k < evals; ++k) residual.evaluate(u, frame, dudt);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = cpu_seconds() - c0;
      const double us = 1e6 * s / (double(evals) * n);
      const ResidualTimings& t = residual.timings();
      const double tot = t.total();
      if (threads == 1 && !moving) us1 = us;
      std::printf("threads %d %-7s %.4f us/cell/residual wall, %.4f us cpu  (primitives %.0f%%, bc %.0f%%, gradients %.0f%%, "
                  "faces %.0f%%, boundary faces %.0f%%, gather %.0f%%)",
                  threads, moving ? "moving" : "fixed", us, 1e6 * cpu / (double(evals) * n), 100 * t.primitives / tot, 100 * t.boundary_states / tot,
                  100 * t.gradients / tot, 100 * t.faces / tot, 100 * t.boundary_faces / tot, 100 * t.gather / tot);
      if (threads == 2 && !moving) std::printf("  efficiency %.0f%%", 100.0 * us1 / (2.0 * us));
      std::printf("\n");
    }
  }
  std::printf("peak RSS %.1f MiB\n", peak_rss_kib() / 1024.0);
  return 0;
}
