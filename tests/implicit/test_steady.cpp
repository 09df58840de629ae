// Verification of the implicit steady solver (issue 7): it converges to the same discrete
// steady state as the explicit local-time-stepping iteration, in a few hundred iterations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynstab/implicit/steady.hpp"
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

TEST(ImplicitSteady, ConvergesToTheLoadsOfExplicitLocalTimeStepping) {
  const FvMesh mesh = solver::build_fv_mesh(testing::body_mesh({}));
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const solver::RigidFrame frame = solver::RigidFrame::attitude(5.0 * deg, 0.0, Eigen::Vector3d(1.5, 0, 0));
  solver::LoadReference ref;
  ref.cg_body = frame.cg_body;
  Residual residual(mesh, fs, solver::Scheme{});
  const State u0 = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);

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

}  // namespace
}  // namespace dynstab::implicit
