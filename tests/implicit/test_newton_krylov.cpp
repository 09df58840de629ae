// Newton–Krylov (implicit::Gmres, SteadySettings::newton_krylov): GMRES against a direct
// solve of small dense systems, and the Newton–Krylov steady iterations on the level-0
// Basic Finner against the LU-SGS iterations' converged loads ("density residual
// down 8 orders in a few hundred iterations").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "dynstab/implicit/krylov.hpp"
#include "dynstab/implicit/steady.hpp"
#include "steady_cases.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::State;

constexpr int n_cells = 4;
constexpr int n_unknowns = 5 * n_cells;

Eigen::VectorXd flat(const State& s) {
  Eigen::VectorXd v(n_unknowns);
  for (int k = 0; k < 5; ++k)
    for (int c = 0; c < n_cells; ++c) v[5 * c + k] = (*s.vars()[static_cast<std::size_t>(k)])[static_cast<std::size_t>(c)];
  return v;
}
void unflat(const Eigen::VectorXd& v, State& s) {
  for (int k = 0; k < 5; ++k)
    for (int c = 0; c < n_cells; ++c) (*s.vars()[static_cast<std::size_t>(k)])[static_cast<std::size_t>(c)] = v[5 * c + k];
}

// A nonsymmetric, indefinite matrix (eigenvalues on both sides of 0, as the pseudo-time
// operator of a growing mode has) and a right-hand side, both fixed.
struct DenseSystem {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_unknowns, n_unknowns);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n_unknowns);
  DenseSystem() {
    for (int i = 0; i < n_unknowns; ++i) {
      b[i] = std::cos(1.3 * i);
      for (int j = 0; j < n_unknowns; ++j) a(i, j) = 0.3 * std::sin(1.0 + 2.1 * i + 0.7 * i * j);
      a(i, i) += (i % 3 == 0 ? -2.0 : 3.0) + 0.1 * i;
    }
  }
  StateOperator op() const {
    return [this](const State& x, State& y) { unflat(a * flat(x), y); };
  }
};

// With as many Krylov vectors as unknowns GMRES is a direct solver: the solution of the
// dense LU solve to 1e-10, preconditioned (by the inverse diagonal) or not.
TEST(Gmres, SolvesASmallIndefiniteSystemToTheDirectSolution) {
  const DenseSystem sys;
  State b(n_cells), x(n_cells);
  unflat(sys.b, b);
  const Eigen::VectorXd exact = sys.a.partialPivLu().solve(sys.b);
  const StateOperator identity = [](const State& v, State& z) { z = v; };
  const Eigen::VectorXd inv_diag = sys.a.diagonal().cwiseInverse();
  const StateOperator jacobi = [&](const State& v, State& z) { unflat(inv_diag.cwiseProduct(flat(v)), z); };
  for (const StateOperator* p : {&identity, &jacobi}) {
    Gmres gmres(n_cells, n_unknowns);
    const KrylovResult r = gmres.solve(sys.op(), *p, b, x, 1e-14);
    EXPECT_LE(r.iterations, n_unknowns);
    EXPECT_LT(r.relative_residual, 1e-12);
    EXPECT_LT((flat(x) - exact).norm(), 1e-10 * exact.norm());
    // The Arnoldi estimate is the true residual.
    EXPECT_NEAR((sys.b - sys.a * flat(x)).norm() / sys.b.norm(), r.relative_residual, 1e-10);
  }
}

// Stopped early at a tolerance, the true residual is the estimate and below the tolerance;
// with fewer vectors than needed it is the best the space gives (below 1, above the
// tolerance). b = 0 gives x = 0.
TEST(Gmres, StopsAtTheToleranceAndReportsTheTrueResidual) {
  const DenseSystem sys;
  State b(n_cells), x(n_cells);
  unflat(sys.b, b);
  const StateOperator identity = [](const State& v, State& z) { z = v; };
  Gmres full(n_cells, n_unknowns);
  const KrylovResult loose = full.solve(sys.op(), identity, b, x, 1e-2);
  const double true_loose = (sys.b - sys.a * flat(x)).norm() / sys.b.norm();
  EXPECT_LT(loose.iterations, n_unknowns);
  EXPECT_LE(true_loose, 1e-2 * (1 + 1e-9));
  EXPECT_NEAR(true_loose, loose.relative_residual, 1e-10);

  Gmres small(n_cells, 3);
  const KrylovResult few = small.solve(sys.op(), identity, b, x, 1e-14);
  EXPECT_EQ(few.iterations, 3);
  EXPECT_GT(few.relative_residual, 1e-2);
  EXPECT_LT(few.relative_residual, 1.0);
  EXPECT_NEAR((sys.b - sys.a * flat(x)).norm() / sys.b.norm(), few.relative_residual, 1e-10);

  State zero(n_cells);
  for (auto* v : zero.vars()) std::fill(v->begin(), v->end(), 0.0);
  const KrylovResult z = full.solve(sys.op(), identity, zero, x, 1e-6);
  EXPECT_EQ(z.iterations, 0);
  EXPECT_EQ(flat(x).norm(), 0.0);
  EXPECT_THROW(Gmres(n_cells, 0), InputError);
}

// The level-0 Basic Finner at M 1.89, α 0: LU-SGS to 1e-3, Newton–Krylov (20 vectors) from
// there with the live limiter, frozen at 1e-5: 8 orders in under 120 iterations (measured
// 75; LU-SGS with the same freezing needs ~600, LimiterFreeze.*), to the loads of the
// LU-SGS iterations converged with the live limiter (1e-6 / 1e-9), within 1e-6. LU-SGS is
// the Rusanov split's here, as when this was measured: with the central-upwind operator the
// drop of 1e-5 comes 30 iterations sooner and the state frozen there keeps Cn = 1.04e-6 of
// asymmetry (88 iterations to 2e-12; docs/performance.md §8.9).
TEST(NewtonKrylov, ConvergesTheBasicFinnerSteadyStateEightOrdersToTheSameLoads) {
  testing::BasicFinnerLevel0 bf;
  const SteadyResult rl = bf.live_reference();
  ASSERT_TRUE(rl.converged);
  Residual& residual = bf.residual;

  State u_nk = bf.u0;
  SteadySettings nk;
  nk.residual_drop = 1e-8;
  nk.loads_tolerance = 1e-9;
  nk.max_iterations = 120;
  nk.freeze_limiter_drop = 1e-5;
  nk.newton_krylov.vectors = 20;
  nk.newton_krylov_drop = 1e-3;
  nk.pseudo.lusgs.op = solver::LuSgsOperator::rusanov;
  const SteadyResult rn = solve_steady(residual, u_nk, bf.frame, bf.ref, nk);
  std::printf("LU-SGS (live): %d iterations to 1e-6; Newton-Krylov from %d, frozen after %d: %d iterations to %.2e, "
              "%ld Jacobian products\n",
              rl.iterations, rn.newton_krylov_from, rn.limiter_frozen_at, rn.iterations, rn.residual_drop,
              rn.krylov_iterations);
  EXPECT_TRUE(rn.converged);
  EXPECT_GT(rn.newton_krylov_from, 0);
  EXPECT_GT(rn.limiter_frozen_at, rn.newton_krylov_from);  // Newton–Krylov ran on the live limiter first
  EXPECT_GT(rn.krylov_iterations, 0);
  testing::expect_same_loads(rn.loads, rl.loads, 1e-6);
}

// Newton–Krylov without a residual whose limiter it can freeze, with time-spectral's
// coupled instances, or with a forcing outside (0, 1) or a finite-difference step outside
// (0, 1e-3] is an input error.
TEST(NewtonKrylov, RefusesWhatItCannotRun) {
  SteadySettings s;
  s.newton_krylov.vectors = 10;
  testing::expect_refused_without_a_residual_and_by_time_spectral(s);
  const FvMesh mesh = solver::build_fv_mesh(testing::body_mesh({}));
  PseudoTimeIterator it(mesh, solver::Gas{1.4});
  EXPECT_THROW(it.set_newton_krylov({.vectors = 10, .forcing = 1.0}), InputError);
  EXPECT_THROW(it.set_newton_krylov({.vectors = -1, .forcing = 0.1}), InputError);
  EXPECT_THROW(it.set_newton_krylov({.vectors = 10, .forcing = 0.1, .perturbation = 0.0}), InputError);
  EXPECT_THROW(it.set_newton_krylov({.vectors = 10, .forcing = 0.1, .perturbation = 1e-2}), InputError);
  it.set_newton_krylov({.vectors = 10, .forcing = 0.1});
  EXPECT_TRUE(it.newton_krylov());
  it.set_newton_krylov({});
  EXPECT_FALSE(it.newton_krylov());
}

}  // namespace
}  // namespace dynstab::implicit
