// Verification of the implicit steady solver: it converges to the same discrete
// steady state as the explicit local-time-stepping iteration, in a few hundred iterations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <numbers>
#include <string>

#include "dynstab/implicit/cell_lines.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/time_integrator.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::State;
constexpr double deg = std::numbers::pi / 180.0;

// Explicit local time stepping (forward Euler, the solver's integrator) until the density
// residual has dropped by `drop`; returns the iterations taken.
int explicit_steady(Residual& residual, State& u, const solver::RigidFrame& frame, double cfl, double drop,
                    int max_iterations) {
  solver::TimeIntegrator integrator(solver::TimeScheme::euler);
  State dudt(u.size());
  std::vector<double> dt;
  const solver::RhsFunction rhs = [&](const State& s, double, State& d) { residual.evaluate(s, frame, d); };
  double r0 = 0;
  for (int k = 0; k < max_iterations; ++k) {
    residual.evaluate(u, frame, dudt);
    const double r = solver::residual_norms(dudt)[0];
    if (k == 0) r0 = r;
    if (r <= drop * r0) return k;
    residual.local_time_steps(cfl, dt);
    integrator.step(u, 0.0, solver::StepSize{0.0, dt}, dudt, rhs);
  }
  return max_iterations;
}

// A body mesh at M 1.89, α 5°, CG 1.5 D with its residual and the free stream; built in
// place (the residual refers to the mesh and the free stream).
struct BodyAtFiveDegrees {
  FvMesh mesh;
  FreeStream fs;
  solver::RigidFrame frame = solver::RigidFrame::attitude(5.0 * deg, 0.0, Eigen::Vector3d(1.5, 0, 0));
  solver::LoadReference ref;
  Residual residual;
  State u0;
  explicit BodyAtFiveDegrees(const testing::BodySpec& spec, double mach = 1.89)
      : mesh(solver::build_fv_mesh(testing::body_mesh(spec))),
        fs{mach, solver::Gas{1.4}},
        residual(mesh, fs, solver::Scheme{}),
        u0(solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas)) {
    ref.cg_body = frame.cg_body;
  }
  BodyAtFiveDegrees(const BodyAtFiveDegrees&) = delete;
  BodyAtFiveDegrees& operator=(const BodyAtFiveDegrees&) = delete;
};

TEST(ImplicitSteady, ConvergesToTheLoadsOfExplicitLocalTimeStepping) {
  BodyAtFiveDegrees b({});
  const FvMesh& mesh = b.mesh;
  const FreeStream& fs = b.fs;
  const solver::RigidFrame& frame = b.frame;
  const solver::LoadReference& ref = b.ref;
  Residual& residual = b.residual;
  const State& u0 = b.u0;

  State u_imp = u0;
  SteadySettings s;
  s.max_iterations = 300;
  s.residual_drop = 1e-8;  // density residual down 8 orders, loads steady to 1e-6
  const SteadyResult imp = solve_steady(residual, u_imp, frame, ref, s);
  std::printf("implicit: %d iterations, %.3f s\n", imp.iterations, imp.wall_s);
  EXPECT_TRUE(imp.converged);  // within a few hundred iterations

  State u_exp = u0;
  const int n_exp = explicit_steady(residual, u_exp, frame, 0.9, 1e-7, 4000);
  std::printf("explicit: %d iterations\n", n_exp);
  const auto exp_loads = solver::integrate_loads(mesh, u_exp, fs, ref);
  for (int c = 0; c < 6; ++c)
    EXPECT_NEAR(imp.loads.total.coefficients[c], exp_loads.total.coefficients[c], 1e-6) << c;
}

// Line-implicit sweeps (lusgs_line_aspect) converge to the same steady state as point
// sweeps (the smoother changes the path, not the answer), here in no more iterations (155
// against 158; the CFL ramp sets most of them on so small a mesh): the body mesh, radially
// stretched 1.35 per cell, has cells 10 times longer than thick at the wall, which form
// radial lines.
TEST(ImplicitSteady, LineImplicitSweepsConvergeToTheSameLoads) {
  testing::BodySpec spec;
  spec.n_x = 12, spec.n_r = 12, spec.stretch = 1.35;
  BodyAtFiveDegrees b(spec);
  const FvMesh& mesh = b.mesh;
  SteadySettings s;
  s.max_iterations = 300;
  s.residual_drop = 1e-8;
  s.pseudo.lusgs.op = solver::LuSgsOperator::rusanov;  // the line sweeps' operator, for both
  State u_point = b.u0;
  const SteadyResult point = solve_steady(b.residual, u_point, b.frame, b.ref, s);
  s.pseudo.lusgs.line_aspect = 4.0;
  const CellLines lines = find_cell_lines(mesh, 4.0);
  ASSERT_GT(lines.cells_in_lines(), mesh.n_cells / 5) << "the test mesh has too few stretched cells";
  State u_lines = b.u0;
  const SteadyResult line = solve_steady(b.residual, u_lines, b.frame, b.ref, s);
  std::printf("point sweeps: %d iterations; line sweeps (%d of %d cells in lines): %d\n", point.iterations,
              lines.cells_in_lines(), mesh.n_cells, line.iterations);
  ASSERT_TRUE(point.converged);
  ASSERT_TRUE(line.converged);
  EXPECT_LE(line.iterations, point.iterations);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(line.loads.total.coefficients[c], point.loads.total.coefficients[c], 1e-6) << c;
}

// The default operator (the residual's own first-order central-upwind flux) and the Rusanov
// split converge to the same steady state (the operator changes the path, not the answer);
// below M 1 the former in fewer iterations, as on the Basic Finner (docs/performance.md §8.9).
TEST(ImplicitSteady, TheCentralUpwindOperatorConvergesASubsonicFlowToTheSameLoadsInFewerIterations) {
  BodyAtFiveDegrees b({}, 0.9);
  SteadySettings s;
  s.max_iterations = 800;
  s.residual_drop = 1e-8;
  SteadyResult result[2];
  for (const auto op : {solver::LuSgsOperator::rusanov, solver::LuSgsOperator::central_upwind}) {
    s.pseudo.lusgs.op = op;
    State u = b.u0;
    result[static_cast<int>(op)] = solve_steady(b.residual, u, b.frame, b.ref, s);
  }
  const SteadyResult& rusanov = result[0];
  const SteadyResult& cu = result[1];
  std::printf("M 0.9: Rusanov split %d iterations, central-upwind operator %d\n", rusanov.iterations, cu.iterations);
  ASSERT_TRUE(rusanov.converged);
  ASSERT_TRUE(cu.converged);
  EXPECT_LT(cu.iterations, rusanov.iterations);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(cu.loads.total.coefficients[c], rusanov.loads.total.coefficients[c], 2e-6) << c;
}

// The solver stage's steady loop with the implicit update plugged in ([solver]
// steady_method = "implicit") converges to the loads of the library's implicit solver.
// The solver stage's implicit steady loop on the small finned body at M 1.89, α 5°, CG 1.5 D,
// writing into tests_out/implicit/<folder> (emptied).
solver::SteadyInputs body_stage_inputs(const mesh::UnstructuredMesh& um, const FvMesh& mesh, const char* folder) {
  solver::SteadyInputs in;
  in.mesh = &um;
  in.fv = &mesh;
  in.flow.mach = 1.89;
  in.flow.alpha_deg = 5.0;
  in.solver.steady_method = solver::SteadyMethod::implicit;
  in.cg_body = Eigen::Vector3d(1.5, 0, 0);
  in.out_dir = std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_out" / "implicit" / folder;
  std::filesystem::remove_all(in.out_dir);
  return in;
}

TEST(ImplicitSteady, DrivesTheSolverStagesSteadyLoopToTheSameLoads) {
  const mesh::UnstructuredMesh um = testing::body_mesh({});
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const solver::RigidFrame frame = solver::RigidFrame::attitude(5.0 * deg, 0.0, Eigen::Vector3d(1.5, 0, 0));
  solver::LoadReference ref;
  ref.cg_body = frame.cg_body;
  Residual residual(mesh, fs, solver::Scheme{});
  State u_lib = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  SteadySettings s;
  s.max_iterations = 300;
  s.residual_drop = 1e-8;
  const SteadyResult lib = solve_steady(residual, u_lib, frame, ref, s);
  ASSERT_TRUE(lib.converged);

  solver::SteadyInputs in = body_stage_inputs(um, mesh, "SteadyLoop");
  ASSERT_EQ(in.cg_body, frame.cg_body);
  in.solver.max_steps = 300;
  in.solver.residual_drop = 1e-8;
  in.solver.load_tolerance = 1e-6;
  in.solver.load_window = 10;
  in.update = steady_update(mesh, fs.gas);
  const solver::SteadyReport rep = solver::solve_steady(in, nullptr);
  EXPECT_TRUE(rep.converged) << rep.reason;
  EXPECT_LT(rep.steps, 300);  // a few hundred iterations, as the library's solver
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(rep.total[c], lib.loads.total.coefficients[c], 1e-6) << c;

  // [solver] freeze_limiter_drop: the loop freezes the limiter at a drop of 1e-5 (it logs
  // it) and goes on to 10 orders, to the same loads.
  in.solver.freeze_limiter_drop = 1e-5;
  in.solver.residual_drop = 1e-10;
  in.solver.max_steps = 600;
  in.update = steady_update(mesh, fs.gas);
  std::filesystem::remove_all(in.out_dir);
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* log = open_memstream(&text, &size);
  const solver::SteadyReport frozen = solver::solve_steady(in, log);
  std::fclose(log);
  const std::string out(text, size);
  std::free(text);
  EXPECT_TRUE(frozen.converged) << frozen.reason;
  EXPECT_NE(out.find("limiter frozen"), std::string::npos) << out;
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(frozen.total[c], lib.loads.total.coefficients[c], 1e-6) << c;

  // [solver] newton_krylov: the same loop switches to Newton–Krylov at a drop of 1e-3 (the
  // loop still freezes the limiter at 1e-5) and reaches 10 orders in fewer iterations, to
  // the same loads.
  NewtonKrylovSwitch nk;
  nk.settings.vectors = 10;
  nk.freeze = false;
  in.update = steady_update(mesh, fs.gas, {}, nk);
  std::filesystem::remove_all(in.out_dir);
  const solver::SteadyReport newton = solver::solve_steady(in, nullptr);
  std::printf("stage loop to 1e-10: LU-SGS %ld iterations, Newton-Krylov %ld\n", frozen.steps, newton.steps);
  EXPECT_TRUE(newton.converged) << newton.reason;
  EXPECT_LT(newton.steps, frozen.steps);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(newton.total[c], lib.loads.total.coefficients[c], 1e-6) << c;
}

// The stage loop's checkpoints keep what the implicit update adds: its CFL ramp, iteration
// count and Newton–Krylov switch, and the limiter frozen at the switch. Stopped before the
// switch (live limiter), at it (ψ to be recorded at the next evaluation) and after it
// (frozen), each time resumed by the same inputs, the solve ends on the very state and
// loads of one that ran through.
TEST(ImplicitSteady, ResumesAcrossTheNewtonKrylovSwitchToTheSameStateBitwise) {
  const mesh::UnstructuredMesh um = testing::body_mesh({});
  const FvMesh mesh = solver::build_fv_mesh(um);
  const FreeStream fs{1.89, solver::Gas{1.4}};
  solver::SteadyInputs in = body_stage_inputs(um, mesh, "SteadyResume");
  in.solver.max_steps = 40;
  in.solver.residual_drop = 1e-14;  // runs to max_steps
  in.solver.load_tolerance = 0.0;
  in.checkpoint_tag = "the same inputs";
  in.checkpoint_interval_s = 0.0;
  NewtonKrylovSwitch nk;
  nk.settings.vectors = 10;
  nk.drop = 1e-12;
  nk.after = 20;  // switches (and freezes) in iteration 20
  in.update = steady_update(mesh, fs.gas, {}, nk);
  in.update_name = "LU-SGS + Newton-Krylov";
  const solver::SteadyReport whole = solver::solve_steady(in, nullptr);
  const State u_whole = solver::read_solution(in.out_dir / solver::solution_file, mesh);
  const std::string loads_whole = read_file(in.out_dir / "forces.csv");

  std::filesystem::remove_all(in.out_dir);
  for (long stop_at : {10L, 20L, 30L}) {  // live, recording, frozen
    long step = stop_at == 10 ? 0 : stop_at - 10;
    in.stop_requested = [&] { return ++step == stop_at; };
    in.update = steady_update(mesh, fs.gas, {}, nk);  // a new process: a new update
    EXPECT_THROW(solver::solve_steady(in, nullptr), StoppedError) << stop_at;
    const solver::StateFile ck = [&] {
      std::string why;
      auto f = solver::read_state_file(in.out_dir / solver::steady_checkpoint_file, "dynstab steady checkpoint 1",
                                       mesh.n_cells, why);
      EXPECT_TRUE(f) << why;
      return f ? *f : solver::StateFile{};
    }();
    ASSERT_NE(ck.find("limiter"), nullptr);
    EXPECT_EQ(*ck.find("limiter"), stop_at == 10 ? "live" : stop_at == 20 ? "recording" : "frozen") << stop_at;
    EXPECT_EQ(*ck.find("update.newton_krylov"), stop_at == 10 ? "off" : "on") << stop_at;
  }
  in.stop_requested = {};
  in.update = steady_update(mesh, fs.gas, {}, nk);
  const solver::SteadyReport rest = solver::solve_steady(in, nullptr);
  EXPECT_EQ(rest.resumed_from_step, 30);
  EXPECT_EQ(rest.steps, whole.steps);
  const State u = solver::read_solution(in.out_dir / solver::solution_file, mesh);
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*u.vars()[v], *u_whole.vars()[v]) << v;  // bitwise
  EXPECT_EQ(read_file(in.out_dir / "forces.csv"), loads_whole);
}

}  // namespace
}  // namespace dynstab::implicit
