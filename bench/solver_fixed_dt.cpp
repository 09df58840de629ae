// dynstab's half of the side-by-side run with rhoCentralFoam (bench/solver_vs_rhocentralfoam.sh):
// N steps of a fixed Δt from the free stream on a mesh.cgns, the same scheme as the
// OpenFOAM case (KNP + minmod, forward Euler: one flux evaluation per step), then the
// wall-time per cell-step and the load coefficients about the CG, total and per patch.
//
//   bench_solver_fixed_dt --mesh mesh.cgns --mach M --steps N --dt DT [--alpha DEG]
//                         [--cg X] [--threads T] [--scheme euler|ssp_rk2] [--limiter NAME]
// DT in D/c∞. Output lines "key value" (parsed by the script).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <numbers>
#include <string>

#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/solver.hpp"

using namespace dynstab;
using namespace dynstab::solver;

int main(int argc, char** argv) {
  std::string mesh_path;
  double mach = 2.0, alpha = 0.0, cg = 5.5, dt = 0.0;
  long steps = 100;
  int threads = 0;
  TimeScheme scheme = TimeScheme::euler;
  Limiter limiter = Limiter::minmod;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--mesh") mesh_path = v;
    else if (k == "--mach") mach = std::stod(v);
    else if (k == "--alpha") alpha = std::stod(v);
    else if (k == "--cg") cg = std::stod(v);
    else if (k == "--dt") dt = std::stod(v);
    else if (k == "--steps") steps = std::stol(v);
    else if (k == "--threads") threads = std::stoi(v);
    else if (k == "--scheme") scheme = v == "ssp_rk2" ? TimeScheme::ssp_rk2 : v == "ssp_rk3" ? TimeScheme::ssp_rk3 : TimeScheme::euler;
    else if (k == "--limiter")
      for (int l = 0; l < 5; ++l)
        if (v == limiter_names[l]) limiter = static_cast<Limiter>(l);
  }
  if (mesh_path.empty() || dt <= 0) {
    std::fprintf(stderr, "usage: bench_solver_fixed_dt --mesh mesh.cgns --mach M --steps N --dt DT [--alpha DEG] [--cg X]\n");
    return 2;
  }
  set_threads(threads);
  const mesh::UnstructuredMesh um = mesh::read_cgns(mesh_path);
  const FvMesh fv = build_fv_mesh(um);
  const FreeStream fs{mach, Gas{1.4}};
  const RigidFrame frame = RigidFrame::attitude(alpha * std::numbers::pi / 180, 0.0, Eigen::Vector3d(cg, 0, 0));
  Residual residual(fv, fs, Scheme{FluxScheme::knp, limiter});
  TimeIntegrator integrator(scheme, fs.gas, fv.cell_from_mesh);
  State u = uniform_state(fv.n_cells, fs.inertial(), fs.gas), dudt(fv.n_cells);
  const RhsFunction rhs = [&](const State& s, double, State& d) { residual.evaluate(s, frame, d); };
  double max_co = 0.0;
  auto cpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  const double c0 = cpu();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    residual.evaluate(u, frame, dudt);
    max_co = std::max(max_co, dt / residual.time_step(1.0));
    integrator.step(u, k * dt, StepSize{dt, {}}, dudt, rhs);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = cpu() - c0;
  LoadReference ref;
  ref.cg_body = frame.cg_body;
  const Loads loads = integrate_loads(fv, u, fs, ref);
  std::printf("cells %d\nsteps %ld\nthreads %d\nwall_s %.4f\ncpu_s %.4f\nus_per_cell_step %.4f\ncpu_us_per_cell_step %.4f\nmax_courant %.4f\n",
              fv.n_cells, steps, max_threads(), wall, cpu_s, 1e6 * wall / (double(steps) * fv.n_cells),
              1e6 * cpu_s / (double(steps) * fv.n_cells), max_co);
  const char* names[6] = {"CA", "CY", "CN", "Cl", "Cm", "Cn"};
  for (int c = 0; c < 6; ++c) std::printf("total.%s %.6f\n", names[c], loads.total.coefficients[static_cast<std::size_t>(c)]);
  for (const PatchLoads& p : loads.patches)
    for (int c = 0; c < 6; ++c) std::printf("%s.%s %.6f\n", p.family.c_str(), names[c], p.coefficients[static_cast<std::size_t>(c)]);
  return 0;
}
