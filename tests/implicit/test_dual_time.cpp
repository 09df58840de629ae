// Verification of BDF2 dual time stepping (issue 7): free-stream preservation on a moving
// distorted mesh, and the harmonic-pitch response against the explicit time-accurate
// solver (the reference), with its step-halving convergence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/solver/loads.hpp"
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

double max_deviation(const State& u, const State& ref) {
  double d = 0;
  for (int v = 0; v < State::n_vars; ++v)
    for (std::size_t i = 0; i < u.rho.size(); ++i) d = std::max(d, std::abs((*u.vars()[v])[i] - (*ref.vars()[v])[i]));
  return d;
}

// Pitch α(t) = α0 + αA sin ωt and roll φ(t) = p t about the CG (fixed in space):
// R = R_y(α) R_x(−φ), ω_body = α̇ (0, cos φ, sin φ) − φ̇ e_x (dynstab/motion.hpp's composition,
// written out here independently).
struct PitchRoll {
  double alpha0 = 0, amplitude = 0, omega = 0, roll_rate = 0;
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();
  RigidFrame operator()(double t) const {
    const double a = alpha0 + amplitude * std::sin(omega * t), ad = amplitude * omega * std::cos(omega * t);
    const double phi = roll_rate * t;
    RigidFrame f = RigidFrame::attitude(a, phi, cg);
    f.omega_body = Eigen::Vector3d(-roll_rate, ad * std::cos(phi), ad * std::sin(phi));
    return f;
  }
};

TEST(DualTime, KeepsAFreeStreamUniformOnAPitchingAndRollingDistortedMesh) {
  const FvMesh mesh = solver::build_fv_mesh(testing::warped_box(8, 1.0, 0.25, mesh::PatchKind::farfield, "farfield"));
  const FreeStream fs{1.89, solver::Gas{1.4}};
  Residual residual(mesh, fs, solver::Scheme{});
  const PitchRoll motion{5 * deg, 15 * deg, 2 * 0.5 * fs.mach, 2 * 0.05 * fs.mach, Eigen::Vector3d(0.3, -0.2, 0.1)};
  const State u_ref = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  State u = u_ref;
  solver::LoadReference ref;
  ref.cg_body = motion.cg;
  DualTimeIntegrator dual(residual, ref);
  dual.start_from_steady(u);
  const double dt = 2 * std::numbers::pi / motion.omega / 50;  // 50 steps per period: 4 periods
  double max_rate = 0;
  for (int k = 0; k < 200; ++k) {
    const RigidFrame f = motion((k + 1) * dt);
    max_rate = std::max(max_rate, f.omega_body.norm());
    dual.step(u, k * dt, dt, f);
  }
  EXPECT_GT(max_rate, 0.5);
  EXPECT_LT(max_deviation(u, u_ref), 1e-12);
}

// Cm (and CN) histories of a harmonic pitch run: explicit SSP-RK3 (reference) and dual time.
struct PitchCase {
  FvMesh mesh = solver::build_fv_mesh(testing::body_mesh({}));
  FreeStream fs{1.89, solver::Gas{1.4}};
  PitchRoll motion;
  solver::LoadReference ref;
  State steady;
  double period = 0;
  double k_reduced = 0.3;  // ωD/(2V)

  PitchCase() {
    motion = {0.0, 2 * deg, 2 * k_reduced * fs.mach, 0.0, Eigen::Vector3d(1.5, 0, 0)};
    period = 2 * std::numbers::pi / motion.omega;
    ref.cg_body = motion.cg;
    Residual residual(mesh, fs, solver::Scheme{});
    steady = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
    SteadySettings s;
    s.residual_drop = 1e-7;
    s.loads_tolerance = 1e-8;
    const SteadyResult r = solve_steady(residual, steady, motion(0.0), ref, s);
    EXPECT_TRUE(r.converged);
  }

  // Cm at t = k·period/samples_per_period, k = 0..2·samples.
  std::vector<double> explicit_cm(int substeps_per_sample, int samples_per_period) {
    Residual residual(mesh, fs, solver::Scheme{});
    State u = steady, dudt(mesh.n_cells);
    solver::TimeIntegrator integrator(solver::TimeScheme::ssp_rk3);
    const solver::RhsFunction rhs = [&](const State& v, double t, State& d) { residual.evaluate(v, motion(t), d); };
    const double dt = period / samples_per_period / substeps_per_sample;
    std::vector<double> cm{solver::integrate_loads(mesh, u, fs, ref).total.coefficients[4]};
    double courant = 0;
    for (int k = 0; k < 2 * samples_per_period; ++k) {
      for (int m = 0; m < substeps_per_sample; ++m) {
        const double t = (k * substeps_per_sample + m) * dt;
        rhs(u, t, dudt);
        courant = std::max(courant, dt / residual.time_step(1.0));
        integrator.step(u, t, solver::StepSize{dt, {}}, dudt, rhs);
      }
      cm.push_back(solver::integrate_loads(mesh, u, fs, ref).total.coefficients[4]);
    }
    std::printf("explicit: Courant %.3f\n", courant);
    return cm;
  }

  std::vector<double> dual_time_cm(int steps_per_period, DualTimeSettings s = {}) {
    Residual residual(mesh, fs, solver::Scheme{});
    State u = steady;
    DualTimeIntegrator dual(residual, ref, s);
    dual.start_from_steady(u);
    const double dt = period / steps_per_period;
    std::vector<double> cm{solver::integrate_loads(mesh, u, fs, ref).total.coefficients[4]};
    int unconverged = 0;
    for (int k = 0; k < 2 * steps_per_period; ++k) {
      const DualTimeStep st = dual.step(u, k * dt, dt, motion((k + 1) * dt));
      unconverged += !st.converged;
      cm.push_back(st.loads.total.coefficients[4]);
    }
    std::printf("dual time %d: %.2f inner per step, %d not converged\n", steps_per_period,
                double(dual.inner_iterations()) / dual.steps(), unconverged);
    return cm;
  }
};

// Largest |a_k − b_k| over the second period (a, b sampled `n` times per period), and the
// amplitude (max − min)/2 of b there.
std::pair<double, double> second_period_difference(const std::vector<double>& a, const std::vector<double>& b,
                                                   int n) {
  double d = 0, lo = 1e300, hi = -1e300;
  for (int k = n; k <= 2 * n; ++k) {
    d = std::max(d, std::abs(a[k] - b[k]));
    lo = std::min(lo, b[k]), hi = std::max(hi, b[k]);
  }
  return {d, 0.5 * (hi - lo)};
}

// Cmα and Cmq + Cmα̇ from the second period of Cm sampled n times per period (Fourier,
// paper Eq. 3.9): Cm ≈ Cm0 + Cmα αA sin ωt + (Cmq + Cmα̇) k αA cos ωt (q* = k αA cos ωt).
std::pair<double, double> derivatives(const std::vector<double>& cm, int n, double amplitude, double k_reduced) {
  double b = 0, c = 0;
  for (int j = 0; j < n; ++j) {
    const double wt = 2 * std::numbers::pi * j / n;
    b += 2.0 / n * cm[static_cast<std::size_t>(n + j)] * std::sin(wt);
    c += 2.0 / n * cm[static_cast<std::size_t>(n + j)] * std::cos(wt);
  }
  return {b / amplitude, c / (amplitude * k_reduced)};
}

TEST(DualTime, FollowsTheExplicitHarmonicPitchResponseAt100StepsPerPeriod) {
  PitchCase c;
  const auto exp = c.explicit_cm(4, 100);
  const auto d100 = c.dual_time_cm(100);
  const auto d200 = c.dual_time_cm(200);
  std::vector<double> d200_at_100;
  for (std::size_t k = 0; k < d200.size(); k += 2) d200_at_100.push_back(d200[k]);
  const auto [diff, amp] = second_period_difference(d100, exp, 100);
  const auto [half, amp2] = second_period_difference(d100, d200_at_100, 100);
  std::printf("amplitude %.6f, dual-explicit %.3e (%.3f %%), 100 vs 200 %.3e (%.3f %%)\n", amp, diff, 100 * diff / amp,
              half, 100 * half / amp);
  EXPECT_LT(diff, 0.01 * amp);
  EXPECT_LT(half, 0.005 * amp);
  const auto [cma_e, cmq_e] = derivatives(exp, 100, c.motion.amplitude, c.k_reduced);
  const auto [cma_1, cmq_1] = derivatives(d100, 100, c.motion.amplitude, c.k_reduced);
  const auto [cma_2, cmq_2] = derivatives(d200_at_100, 100, c.motion.amplitude, c.k_reduced);
  std::printf("Cma %.5f %.5f %.5f  Cmq+Cmad %.5f %.5f %.5f\n", cma_e, cma_1, cma_2, cmq_e, cmq_1, cmq_2);
  EXPECT_NEAR(cma_1, cma_e, 0.01 * std::abs(cma_e));
  EXPECT_NEAR(cmq_1, cmq_e, 0.01 * std::abs(cmq_e));
  EXPECT_NEAR(cma_1, cma_2, 0.005 * std::abs(cma_2));
  EXPECT_NEAR(cmq_1, cmq_2, 0.005 * std::abs(cmq_2));
}

}  // namespace
}  // namespace dynstab::implicit
