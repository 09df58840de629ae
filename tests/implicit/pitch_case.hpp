// The harmonic-pitch case shared by the dual-time and time-spectral tests: a small body of
// revolution pitching about its CG, its steady start, and the explicit reference (computed
// once per test executable).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/time_integrator.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit::testing {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::RigidFrame;
using solver::State;
inline constexpr double deg = std::numbers::pi / 180.0;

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

// Cm (and CN) histories of a harmonic pitch run: explicit SSP-RK3 (reference) and dual time.
struct PitchCase {
  FvMesh mesh = solver::build_fv_mesh(body_mesh({}));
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
inline std::pair<double, double> second_period_difference(const std::vector<double>& a, const std::vector<double>& b,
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
inline std::pair<double, double> derivatives(const std::vector<double>& cm, int n, double amplitude, double k_reduced) {
  double b = 0, c = 0;
  for (int j = 0; j < n; ++j) {
    const double wt = 2 * std::numbers::pi * j / n;
    b += 2.0 / n * cm[static_cast<std::size_t>(n + j)] * std::sin(wt);
    c += 2.0 / n * cm[static_cast<std::size_t>(n + j)] * std::cos(wt);
  }
  return {b / amplitude, c / (amplitude * k_reduced)};
}

/// The explicit reference of the default PitchCase at 4 substeps of T/100 (Courant ≈ 0.4),
/// Cm at t = kT/100, k = 0..200; computed once.
inline const std::vector<double>& explicit_pitch_reference() {
  static const std::vector<double> cm = [] {
    PitchCase c;
    return c.explicit_cm(4, 100);
  }();
  return cm;
}

}  // namespace dynstab::implicit::testing
