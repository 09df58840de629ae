// Verification of the constant-roll-rate fast paths: the steady rotating-frame
// solution and BDF2 dual time against the explicit time-accurate CRRM run (the reference)
// on a small finned body at α = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/rotating_frame.hpp"
#include "dynstab/solver/time_integrator.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::RigidFrame;
using solver::State;
constexpr double deg = std::numbers::pi / 180.0;

testing::BodySpec finned_body() {
  testing::BodySpec s;
  s.fins = true;
  s.n_x = 16, s.n_r = 8, s.n_theta = 16;
  s.fin_chord_cells = 5, s.fin_span_cells = 4;
  return s;
}

// CRRM at α = 0 (Eqs. 3.14–3.15): φ = p t, p = 2p*M, R = R_x(−φ), ω_body = −p e_x.
RigidFrame roll_frame(double t, double p, const Eigen::Vector3d& cg) {
  RigidFrame f = RigidFrame::attitude(0.0, p * t, cg);
  f.omega_body = Eigen::Vector3d(-p, 0, 0);
  return f;
}

struct RollCase {
  FvMesh mesh = solver::build_fv_mesh(testing::body_mesh(finned_body()));
  FreeStream fs{1.89, solver::Gas{1.4}};
  solver::LoadReference ref;
  double p_star = 0.05, p = 2 * p_star * fs.mach;
  double t_end = 3 * 3.0 / fs.mach;  // three flow-through times of the body
  State steady;
  SteadySettings steady_settings;

  RollCase() {
    ref.cg_body = Eigen::Vector3d(1.8, 0, 0);
    steady_settings.residual_drop = 1e-7;
    steady_settings.loads_tolerance = 1e-8;
    Residual residual(mesh, fs, solver::Scheme{});
    steady = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    EXPECT_TRUE(solve_steady(residual, steady, roll_frame(0, 0, ref.cg_body), ref, steady_settings).converged);
  }

  // Explicit SSP-RK3 CRRM from the steady state: Cl after each of n_samples equal
  // intervals of [0, t_end], each of `substeps` steps (Courant ≤ 0.5 when substeps = 0).
  std::vector<double> explicit_cl(int n_samples, int substeps) {
    Residual residual(mesh, fs, solver::Scheme{});
    State u = steady, dudt(mesh.n_cells);
    if (substeps == 0) {
      residual.evaluate(u, roll_frame(0, p, ref.cg_body), dudt);
      substeps = static_cast<int>(std::ceil(t_end / n_samples / residual.time_step(0.5)));
    }
    solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk3);
    const solver::RhsFunction rhs = [&](const State& v, double t, State& d) {
      residual.evaluate(v, roll_frame(t, p, ref.cg_body), d);
    };
    const double dt = t_end / n_samples / substeps;
    std::vector<double> cl;
    for (int k = 0; k < n_samples * substeps; ++k) {
      rhs(u, k * dt, dudt);
      integrator.step(u, k * dt, solver::StepSize{dt, {}}, dudt, rhs);
      if ((k + 1) % substeps == 0) cl.push_back(solver::integrate_loads(mesh, u, fs, ref).total.coefficients[3]);
    }
    return cl;
  }
};

TEST(RotatingFrame, GivesTheRollDampingOfTheTimeAccurateConstantRollRateRun) {
  RollCase c;
  Residual residual(c.mesh, c.fs, solver::Scheme{});
  const double cl0 = solver::integrate_loads(c.mesh, c.steady, c.fs, c.ref).total.coefficients[3];
  EXPECT_LT(std::abs(cl0), 1e-10);  // Cl₀ = 0: the "+" fins' symmetry (Eq. 3.17)
  State rot = c.steady;
  const SteadyResult rf = solve_rotating_frame(residual, rot, c.p_star, c.ref, c.steady_settings);
  EXPECT_TRUE(rf.converged);
  const double clp_rot = rf.loads.total.coefficients[3] / c.p_star;
  const auto cl = c.explicit_cl(30, 0);
  const double clp_exp = cl.back() / c.p_star;
  std::printf("rotating frame: %d iterations, Clp %.8f; explicit CRRM: Clp %.8f (%.8f at 2/3)\n", rf.iterations,
              clp_rot, clp_exp, cl[19] / c.p_star);
  EXPECT_LT(clp_rot, 0.0);  // roll damping
  EXPECT_NEAR(clp_rot, clp_exp, 0.01 * std::abs(clp_exp));
  // The body-frame form is the same discrete operator: once the transient has left, the
  // time-accurate run sits on the rotating-frame steady state to its convergence level.
  EXPECT_NEAR(clp_rot, clp_exp, 1e-5 * std::abs(clp_exp));
}

TEST(DualTime, FollowsTheExplicitConstantRollRateRunAtOneStepPerDegree) {
  RollCase c;
  const double dt = physical_time_step(c.t_end, deg / c.p, 1.0);  // 1 step per degree of roll
  const int n = static_cast<int>(std::lround(c.t_end / dt));
  Residual residual(c.mesh, c.fs, solver::Scheme{});
  State u = c.steady;
  DualTimeIntegrator dual(residual, c.ref);
  dual.start_from_steady(u);
  std::vector<double> cl_dual;
  for (int k = 0; k < n; ++k) cl_dual.push_back(dual.step(u, k * dt, dt, roll_frame((k + 1) * dt, c.p, c.ref.cg_body)).loads.total.coefficients[3]);
  const auto cl_exp = c.explicit_cl(n, 4);
  double diff = 0;
  for (int k = n / 3; k < n; ++k) diff = std::max(diff, std::abs(cl_dual[k] - cl_exp[k]));
  std::printf("dual time: %d steps, %.2f inner per step, max |dCl| after the first third %.3e of Cl %.6f\n", n,
              double(dual.inner_iterations()) / n, diff, cl_exp.back());
  EXPECT_LT(diff, 0.01 * std::abs(cl_exp.back()));
  EXPECT_NEAR(cl_dual.back(), cl_exp.back(), 0.01 * std::abs(cl_exp.back()));
}

// The inner iterations of a step stop once r* is below a fraction of the density's rate of
// change over the last step (the extrapolated guess is then already close): Cl is that of
// inner iterations stopped by the drop relative to their first residual alone, in fewer;
// and again when the loads criterion watches only Cl, as a roll's run does.
TEST(DualTime, StopsItsInnerIterationsAtTheStepsOwnScaleWithTheSameRollingMoment) {
  RollCase c;
  const double dt = physical_time_step(c.t_end, deg / c.p, 1.0);
  const int n = static_cast<int>(std::lround(c.t_end / dt));
  auto run = [&](const DualTimeSettings& s, double& inner_per_step) {
    Residual residual(c.mesh, c.fs, solver::Scheme{});
    State u = c.steady;
    DualTimeIntegrator dual(residual, c.ref, s);
    dual.start_from_steady(u);
    std::vector<double> cl;
    for (int k = 0; k < n; ++k) cl.push_back(dual.step(u, k * dt, dt, roll_frame((k + 1) * dt, c.p, c.ref.cg_body)).loads.total.coefficients[3]);
    inner_per_step = double(dual.inner_iterations()) / n;
    return cl;
  };
  DualTimeSettings relative_only;
  relative_only.inner_rate_drop = 0.0;
  double inner_relative = 0, inner_default = 0;
  const auto a = run(relative_only, inner_relative);
  const auto b = run({}, inner_default);
  double diff = 0;
  for (int k = 0; k < n; ++k) diff = std::max(diff, std::abs(b[k] - a[k]));
  std::printf("inner per step %.2f -> %.2f; max |dCl| %.3e of Cl %.6f\n", inner_relative, inner_default, diff, a.back());
  EXPECT_GT(DualTimeSettings{}.inner_rate_drop, 0.0);
  EXPECT_LT(inner_default, 0.9 * inner_relative);  // measured 6.94 -> 5.65 per step, Cl 2e-5 apart
  EXPECT_LT(diff, 1e-4 * std::abs(a.back()));
  // A roll's run watches only Cl (the loads its derivative is made of): fewer still, the same Cl.
  DualTimeSettings roll_loads;
  roll_loads.loads_watched = {false, false, false, true, false, false};
  double inner_roll = 0;
  const auto c_roll = run(roll_loads, inner_roll);
  double diff_roll = 0;
  for (int k = 0; k < n; ++k) diff_roll = std::max(diff_roll, std::abs(c_roll[k] - a[k]));
  std::printf("watching Cl only: inner per step %.2f; max |dCl| %.3e\n", inner_roll, diff_roll);
  EXPECT_LE(inner_roll, inner_default);
  EXPECT_LT(diff_roll, 1e-4 * std::abs(a.back()));
}

}  // namespace
}  // namespace dynstab::implicit
