// Verification of the time-spectral (harmonic balance) solution of harmonic pitch:
// the spectral derivative is exact for the resolved harmonics, and Cmα, Cmq + Cmα̇ from the
// instances agree with the explicit time-accurate run (the reference), converging with N.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynstab/implicit/time_spectral.hpp"
#include "pitch_case.hpp"

namespace dynstab::implicit {
namespace {

using solver::Residual;
using solver::State;
using testing::PitchCase;

TEST(TimeSpectral, DerivativeMatrixIsExactForTheResolvedHarmonics) {
  const double period = 2.7, pi = std::numbers::pi;
  for (int n : {3, 5, 9}) {
    const auto d = spectral_derivative_matrix(n, period);
    const double w = 2 * pi / period;
    for (int k = 0; k <= (n - 1) / 2; ++k)
      for (int i = 0; i < n; ++i) {
        double du = 0;
        for (int j = 0; j < n; ++j) du += d[static_cast<std::size_t>(i * n + j)] * std::sin(k * w * period * j / n + 0.4);
        EXPECT_NEAR(du, k * w * std::cos(k * w * period * i / n + 0.4), 1e-12) << n << " " << k;
      }
  }
}

TEST(TimeSpectral, GivesThePitchDerivativesOfTheExplicitHarmonicRun) {
  PitchCase c;
  const auto& exp = testing::explicit_pitch_reference();
  const auto [cma_e, cmq_e] = testing::derivatives(exp, 100, c.motion.amplitude, c.k_reduced);
  std::printf("explicit: Cma %.5f Cmq+Cmad %.5f\n", cma_e, cmq_e);
  Residual residual(c.mesh, c.fs, solver::Scheme{});
  std::vector<double> err_a, err_q;
  for (int n : {3, 5, 7}) {
    TimeSpectralSettings ts;
    ts.instances = n;
    ts.iterations.residual_drop = 1e-6;
    ts.iterations.loads_tolerance = 1e-7;
    std::vector<State> inst;
    const TimeSpectralResult r = solve_time_spectral(residual, inst, c.steady, c.period, c.motion, c.ref, ts);
    EXPECT_TRUE(r.converged) << n;
    std::vector<double> cm;
    for (const auto& co : r.coefficients) cm.push_back(co[4]);
    const PitchDerivatives pd = pitch_derivatives(kinematics::first_harmonic(cm), c.motion.amplitude, c.k_reduced);
    err_a.push_back(std::abs(pd.cm_alpha - cma_e) / std::abs(cma_e));
    err_q.push_back(std::abs(pd.cm_q_plus_cm_alpha_dot - cmq_e) / std::abs(cmq_e));
    std::printf("N = %d: %d iterations, %.2f s, Cma %.5f (%.3f %%), Cmq+Cmad %.5f (%.3f %%)\n", n, r.iterations,
                r.wall_s, pd.cm_alpha, 100 * err_a.back(), pd.cm_q_plus_cm_alpha_dot, 100 * err_q.back());
  }
  EXPECT_LT(err_a[1], 0.02);  // the default N = 5
  EXPECT_LT(err_q[1], 0.02);
  EXPECT_LT(err_a[2], err_a[0]);  // converging with N
  EXPECT_LT(err_q[2], err_q[0]);
}

TEST(TimeSpectral, NeedsTheSpectralRadiusOnTheDiagonalToConvergeInAFewHundredIterations) {
  PitchCase c;
  Residual residual(c.mesh, c.fs, solver::Scheme{});
  std::vector<int> iterations;
  for (double pc : {1.0, 0.0}) {
    TimeSpectralSettings ts;
    ts.instances = 7;
    ts.preconditioning = pc;
    ts.iterations.residual_drop = 1e-6;
    ts.iterations.loads_tolerance = 1e-7;
    ts.iterations.max_iterations = 250;
    std::vector<State> inst;
    const TimeSpectralResult r = solve_time_spectral(residual, inst, c.steady, c.period, c.motion, c.ref, ts);
    std::printf("preconditioning %.1f: %d iterations, converged %d, drop %.2e\n", pc, r.iterations, r.converged,
                r.residual_drop);
    EXPECT_EQ(r.converged, pc > 0.0);
  }
}

}  // namespace
}  // namespace dynstab::implicit
