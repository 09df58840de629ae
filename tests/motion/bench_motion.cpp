// Moving-mesh overhead per time step: the same explicit step on a
// fixed mesh (RigidFrame at a fixed attitude) and on the rigidly moving mesh of a harmonic
// pitch (frame of the motion at every stage time), on the same state. Not a test: prints
// its figures (min over repeats, interleaved, to damp the noise of a shared machine).
//
//   bench_motion [--mesh mesh.cgns | --level L | --annulus NX NR NT] [--steps N]
//                [--repeats R] [--threads T] [--scheme euler|ssp_rk2|ssp_rk3]
//
// Default: the mesher's level-0 Basic Finner when the mesher is built, else an annulus.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <string>

#include "dynstab/mesh_cgns.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/solver/parallel.hpp"
#include "test_meshes.hpp"
#ifdef DYNSTAB_BENCH_MESHER
#include "dynstab/mesher.hpp"
#endif

using namespace dynstab;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// CPU time of this process (all threads): steadier than wall time on a shared machine.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  std::string mesh_path;
  int level = 0, steps = 40, repeats = 3, threads = 0;
  int ax = 0, ar = 0, at = 0;
  solver::TimeScheme scheme = solver::TimeScheme::euler;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mesh" && i + 1 < argc) mesh_path = argv[++i];
    else if (a == "--level" && i + 1 < argc) level = std::atoi(argv[++i]);
    else if (a == "--annulus" && i + 3 < argc) ax = std::atoi(argv[++i]), ar = std::atoi(argv[++i]), at = std::atoi(argv[++i]);
    else if (a == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--scheme" && i + 1 < argc) {
      const std::string s = argv[++i];
      scheme = s == "ssp_rk2" ? solver::TimeScheme::ssp_rk2 : s == "ssp_rk3" ? solver::TimeScheme::ssp_rk3 : solver::TimeScheme::euler;
    } else {
      std::fprintf(stderr, "usage: bench_motion [--mesh F | --level L | --annulus NX NR NT] [--steps N] [--repeats R] [--threads T] [--scheme S]\n");
      return 2;
    }
  }
  solver::set_threads(threads);

  mesh::UnstructuredMesh um;
  std::string what;
  Eigen::Vector3d cg(5.5, 0, 0);
  if (!mesh_path.empty()) {
    um = mesh::read_cgns(mesh_path);
    what = mesh_path;
  } else if (ax > 0) {
    um = motion::test::cylinder_annulus(ax, ar, at, 3.0, 2.5, 1.2, 0.08);
    what = "annulus";
    cg = Eigen::Vector3d(1.5, 0, 0);
  } else {
#ifdef DYNSTAB_BENCH_MESHER
    mesher::MeshConfig mc;
    mc.level = level;
    um = mesher::build_mesh(geometry::GeometryConfig{}, mc).mesh;
    what = "Basic Finner level " + std::to_string(level);
#else
    um = motion::test::cylinder_annulus(48, 24, 48, 3.0, 2.5, 1.2, 0.08);
    what = "annulus 48x24x48";
    cg = Eigen::Vector3d(1.5, 0, 0);
#endif
  }
  const solver::FvMesh fv = solver::build_fv_mesh(um);
  const solver::FreeStream fs{1.89, solver::Gas{1.4}};
  solver::Residual residual(fv, fs, solver::Scheme{});
  motion::MotionConfig cfg;
  cfg.params = motion::HarmonicPitchConfig{0.0, 1.0, 0.1, 3.0, 0.0, 0.0};
  const motion::Motion motion = cfg.motion(fs.mach);
  const solver::RigidFrame fixed = motion::static_frame(motion.initial(), cg);

  // A developed state: 100 local-time steps from the free stream, so that limiters work.
  solver::State u0 = solver::uniform_state(fv.n_cells, fs.inertial(), fs.gas);
  {
    solver::TimeIntegrator integ(solver::TimeScheme::ssp_rk2);
    solver::State d(fv.n_cells);
    std::vector<double> loc;
    const solver::RhsFunction rhs = [&](const solver::State& a, double, solver::State& dd) { residual.evaluate(a, fixed, dd); };
    for (int k = 0; k < 100; ++k) {
      rhs(u0, 0, d);
      residual.local_time_steps(0.8, loc);
      integ.step(u0, 0, solver::StepSize{0, loc}, d, rhs);
    }
  }
  motion::RunSettings s;
  s.time_scheme = scheme;
  s.frames = 0;
  s.max_steps = steps;
  const double dt = motion::motion_time_step(motion, residual, u0, cg, s);
  s.time_step = dt;  // both runs at the same Δt; no CFL sampling inside the timed loop
  solver::LoadReference ref;
  ref.cg_body = cg;

  double best_fixed = 1e300, best_moving = 1e300, best_moving_out = 1e300, best_fixed_out = 1e300;
  double best_fixed_cpu = 1e300, best_moving_cpu = 1e300;  // whole loop (steps, loads, history)
  for (int r = 0; r < repeats; ++r) {
    {  // fixed mesh: the same loop with a constant frame, loads every step as well
      solver::State u = u0, dudt(fv.n_cells);
      solver::TimeIntegrator integ(scheme);
      const solver::RhsFunction rhs = [&](const solver::State& a, double, solver::State& dd) { residual.evaluate(a, fixed, dd); };
      double step_s = 0, out_s = 0;
      const double c0 = cpu_seconds();
      for (int k = 0; k < steps; ++k) {
        auto t0 = Clock::now();
        rhs(u, k * dt, dudt);
        integ.step(u, k * dt, solver::StepSize{dt, {}}, dudt, rhs);
        step_s += since(t0);
        t0 = Clock::now();
        volatile double cm = solver::integrate_loads(fv, u, fs, ref).total.coefficients[4];
        (void)cm;
        out_s += since(t0);
      }
      best_fixed_cpu = std::min(best_fixed_cpu, (cpu_seconds() - c0) / steps);
      best_fixed = std::min(best_fixed, step_s / steps);
      best_fixed_out = std::min(best_fixed_out, out_s / steps);
    }
    {  // moving mesh: run_motion (frames from the motion at every stage time)
      solver::State u = u0;
      const double c0 = cpu_seconds();
      const motion::RunStats st = motion::run_motion(motion, residual, u, ref, s, {});
      best_moving_cpu = std::min(best_moving_cpu, (cpu_seconds() - c0) / static_cast<double>(st.steps));
      best_moving = std::min(best_moving, st.step_s / static_cast<double>(st.steps));
      best_moving_out = std::min(best_moving_out, st.output_s / static_cast<double>(st.steps + 1));
    }
  }
  std::printf("mesh: %s, %d cells, %d faces; scheme %s, %d steps x %d repeats, %d threads\n", what.c_str(),
              fv.n_cells, fv.n_faces, std::string(solver::time_scheme_name(scheme)).c_str(), steps, repeats,
              solver::max_threads());
  std::printf("fixed mesh : %.4f s/step (%.3f us/cell/step), loads %.5f s/step\n", best_fixed,
              1e6 * best_fixed / fv.n_cells, best_fixed_out);
  std::printf("moving mesh: %.4f s/step (%.3f us/cell/step), loads+history %.5f s/step\n", best_moving,
              1e6 * best_moving / fv.n_cells, best_moving_out);
  std::printf("moving-mesh overhead per step: %+.1f %% wall (with loads: %+.1f %%); CPU time with loads: "
              "fixed %.4f s, moving %.4f s, %+.1f %%\n",
              100.0 * (best_moving / best_fixed - 1.0),
              100.0 * ((best_moving + best_moving_out) / (best_fixed + best_fixed_out) - 1.0), best_fixed_cpu,
              best_moving_cpu, 100.0 * (best_moving_cpu / best_fixed_cpu - 1.0));
  return 0;
}
