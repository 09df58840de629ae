// Limiter freezing (solver::LimiterFreeze, implicit::SteadySettings::
// freeze_limiter_drop): the minmod limiter's switching leaves the steady iterations on the
// Basic Finner in a limit cycle (density residual near 2e-7 of its first value); with the
// limiter values frozen once the residual has fallen by 1e-5 the residual is smooth and the
// same iterations take it down 8 orders ("density residual down 8 orders"), to the
// same loads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/solver/limiter_freeze.hpp"
#include "steady_cases.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::State;
using testing::max_deviation;

double max_abs(const State& a) {
  double d = 0;
  for (int v = 0; v < State::n_vars; ++v)
    for (double x : *a.vars()[v]) d = std::max(d, std::abs(x));
  return d;
}

// Frozen at u, the residual equals the live one at u (to round-off: ψΔ/Δ·Δ); elsewhere it differs (the limiter no longer follows the state); released, it is the
// live residual again, bit for bit.
TEST(LimiterFreeze, EqualsTheLiveResidualWhereFrozenAndIsLiveAgainWhenReleased) {
  const FvMesh mesh = solver::build_fv_mesh(testing::body_mesh({}));
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const solver::RigidFrame frame = solver::RigidFrame::attitude(0.1, 0.0, Eigen::Vector3d(1.5, 0, 0));
  solver::LoadReference ref;
  ref.cg_body = frame.cg_body;
  Residual residual(mesh, fs, solver::Scheme{});
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  SteadySettings s;
  s.max_iterations = 40;  // a developing flow: shocks, limiter active
  solve_steady(residual, u, frame, ref, s);

  State live(mesh.n_cells), frozen(mesh.n_cells), again(mesh.n_cells);
  residual.evaluate(u, frame, live);
  solver::LimiterFreeze limiter(residual);
  ASSERT_FALSE(limiter.frozen());
  limiter.freeze();
  EXPECT_TRUE(limiter.frozen());
  EXPECT_TRUE(limiter.recording());
  limiter.evaluate(u, frame, frozen);  // records ψ at u (with the live values)
  EXPECT_FALSE(limiter.recording());
  EXPECT_EQ(max_deviation(frozen, live), 0.0);
  limiter.evaluate(u, frame, frozen);  // uses the recorded ψ
  EXPECT_LT(max_deviation(frozen, live), 1e-9 * max_abs(live));
  EXPECT_GT(limiter.memory_bytes(), 0u);

  State v = u;  // another state: the live limiter would choose other values
  for (std::size_t i = 0; i < v.rho.size(); ++i) v.rho[i] *= 1.0 + 0.05 * std::sin(37.0 * double(i));
  Residual fresh(mesh, fs, solver::Scheme{});
  State live_v(mesh.n_cells), frozen_v(mesh.n_cells);
  fresh.evaluate(v, frame, live_v);
  limiter.evaluate(v, frame, frozen_v);
  EXPECT_GT(max_deviation(frozen_v, live_v), 1e-3 * max_abs(live_v));
  residual.evaluate(v, frame, again);  // the residual itself stays live
  EXPECT_EQ(max_deviation(again, live_v), 0.0);

  limiter.release();
  EXPECT_FALSE(limiter.frozen());
  limiter.evaluate(v, frame, again);
  EXPECT_EQ(max_deviation(again, live_v), 0.0);
}

// The level-0 Basic Finner at M 1.89, α 0 (docs/performance.md "Limiter freezing"): frozen
// at a drop of 1e-5 the density residual falls 8 orders within 800 iterations, and the
// loads are those of the live limiter converged to 1e-6 / 1e-9, within 1e-6.
TEST(LimiterFreeze, ConvergesTheBasicFinnerSteadyStateEightOrdersToTheSameLoads) {
  testing::BasicFinnerLevel0 bf;
  const SteadyResult rl = bf.live_reference();
  ASSERT_TRUE(rl.converged);
  Residual& residual = bf.residual;
  const State& u0 = bf.u0;
  const auto& frame = bf.frame;
  const auto& ref = bf.ref;

  State u_frozen = u0;
  SteadySettings frozen;
  frozen.residual_drop = 1e-8;
  frozen.loads_tolerance = 1e-9;
  frozen.max_iterations = 800;
  frozen.freeze_limiter_drop = 1e-5;
  const SteadyResult rf = solve_steady(residual, u_frozen, frame, ref, frozen);
  std::printf("live: %d iterations to 1e-6; frozen after %d: %d iterations to %.2e\n", rl.iterations,
              rf.limiter_frozen_at, rf.iterations, rf.residual_drop);
  EXPECT_TRUE(rf.converged);
  EXPECT_GT(rf.limiter_frozen_at, 0);
  testing::expect_same_loads(rf.loads, rl.loads, 1e-6);
}

// A freeze setting with no residual to freeze, or with coupled instances, is an input
// error, not silently ignored.
TEST(LimiterFreeze, NeedsAResidualToFreeze) {
  SteadySettings s;
  s.freeze_limiter_drop = 1e-5;
  testing::expect_refused_without_a_residual_and_by_time_spectral(s);
}

}  // namespace
}  // namespace dynstab::implicit
