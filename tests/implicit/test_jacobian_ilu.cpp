// The frozen scheme's Jacobian by coloured finite differences and its block ILU(0)
// (implicit::FrozenJacobianIlu): the assembled operator against the residual's own
// finite-difference products, the colouring against its definition, and ILU(0) against the
// exact solve on a mesh that is one line of cells (where it is exact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynstab/implicit/jacobian_ilu.hpp"
#include "dynstab/implicit/steady.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FreeStream;
using solver::FvMesh;
using solver::Residual;
using solver::State;
constexpr double deg = 3.14159265358979323846 / 180.0;
constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }

double rms_difference(const State& a, const State& b, double& norm_b) {
  double d = 0, n = 0;
  for (int k = 0; k < 5; ++k)
    for (std::size_t c = 0; c < a.rho.size(); ++c) {
      const double x = (*a.vars()[sz(k)])[c] - (*b.vars()[sz(k)])[c], y = (*b.vars()[sz(k)])[c];
      d += x * x, n += y * y;
    }
  norm_b = std::sqrt(n);
  return std::sqrt(d);
}

// A smooth direction z (every variable, every cell) for the products.
State direction(const FvMesh& mesh) {
  State z(mesh.n_cells);
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const double x = mesh.cx[sz(c)], y = mesh.cy[sz(c)], w = mesh.cz[sz(c)];
    z.rho[sz(c)] = std::sin(1.3 * x + 0.4 * y);
    z.mx[sz(c)] = std::cos(0.7 * x - 0.9 * w);
    z.my[sz(c)] = 0.5 * std::sin(2.1 * y + x);
    z.mz[sz(c)] = 0.3 * std::cos(1.7 * w - 0.2 * x);
    z.energy[sz(c)] = std::sin(0.5 * x + y + w);
  }
  return z;
}

// The small finned body at 5° after 40 LU-SGS iterations (a flow with shocks and a wake),
// the limiter frozen there: the assembled J z is the residual's own [r(u + εz) − r(u)]/ε.
TEST(FrozenJacobianIlu, AssembledJacobianIsTheFrozenResidualsOwnDerivative) {
  const FvMesh mesh = solver::build_fv_mesh(testing::body_mesh({}));
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const solver::RigidFrame frame = solver::RigidFrame::attitude(5.0 * deg, 0.0, Eigen::Vector3d(1.5, 0, 0));
  Residual residual(mesh, fs, solver::Scheme{});
  const PseudoRhs rhs = [&](const State& v, State& r) { residual.evaluate(v, frame, r); };
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  PseudoTimeIterator it(mesh, fs.gas);
  for (int k = 0; k < 40; ++k) it.iterate(u, frame, rhs, 0.0);
  residual.freeze_limiter();
  State r0(mesh.n_cells), r1(mesh.n_cells);
  rhs(u, r0);  // records ψ at u

  FrozenJacobianIlu ilu(mesh);
  std::printf("distance-2 colours: %d for %d cells\n", ilu.colours(), mesh.n_cells);
  ilu.assemble(u, r0, rhs, 1e-7);
  ilu.factorise(std::vector<double>(sz(mesh.n_cells), 0.0));  // M = −J
  const State z = direction(mesh);
  State mz;
  ilu.multiply(z, mz);
  const double eps = 1e-6;
  State ue = u;
  for (int k = 0; k < 5; ++k)
    for (std::size_t c = 0; c < u.rho.size(); ++c) (*ue.vars()[sz(k)])[c] += eps * (*z.vars()[sz(k)])[c];
  rhs(ue, r1);
  State jz(mesh.n_cells);  // −J z by the residual
  for (int k = 0; k < 5; ++k)
    for (std::size_t c = 0; c < u.rho.size(); ++c)
      (*jz.vars()[sz(k)])[c] = -((*r1.vars()[sz(k)])[c] - (*r0.vars()[sz(k)])[c]) / eps;
  double norm = 0;
  const double diff = rms_difference(mz, jz, norm);
  std::printf("assembled vs residual product: %.3e relative\n", diff / norm);
  EXPECT_LT(diff, 1e-4 * norm);
}

// On a line of cells every cell has two face neighbours: M is block tridiagonal and its
// ILU(0) is its exact LU factorisation, with or without the added dissipation.
TEST(FrozenJacobianIlu, IsTheExactInverseOnALineOfCells) {
  testing::Block b;
  b.ni = 16;
  b.position = [](int i, int j, int k) { return Eigen::Vector3d(0.1 * i + 0.002 * i * i, 0.3 * j, 0.3 * k); };
  b.side_family = {"farfield", "farfield", "farfield", "farfield", "farfield", "farfield"};
  const FvMesh mesh = solver::build_fv_mesh(testing::block_mesh(b));
  const FreeStream fs{1.89, solver::Gas{1.4}};
  const solver::RigidFrame frame = solver::RigidFrame::attitude(10.0 * deg, 0.0, Eigen::Vector3d::Zero());
  Residual residual(mesh, fs, solver::Scheme{});
  const PseudoRhs rhs = [&](const State& v, State& r) { residual.evaluate(v, frame, r); };
  State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  for (index_t c = 0; c < mesh.n_cells; ++c) {  // a non-uniform valid state
    const double f = 1.0 + 0.2 * std::sin(0.9 * double(c));
    u.rho[sz(c)] *= f;
    u.energy[sz(c)] *= f * f;
  }
  residual.freeze_limiter();
  State r0(mesh.n_cells);
  rhs(u, r0);
  FrozenJacobianIlu ilu(mesh);
  EXPECT_EQ(ilu.colours(), 3);  // a line: cells 0, 1, 2 apart
  ilu.assemble(u, r0, rhs, 1e-7);
  std::vector<double> inv_dtau(sz(mesh.n_cells));
  for (index_t c = 0; c < mesh.n_cells; ++c) inv_dtau[sz(c)] = 0.5 + 0.1 * double(c % 3);
  std::vector<double> waves(sz(mesh.n_faces));
  for (index_t f = 0; f < mesh.n_faces; ++f) waves[sz(f)] = 0.2 + 0.05 * double(f % 4);
  const State z0 = direction(mesh);
  for (double sigma : {0.0, 0.5}) {
    ilu.factorise(inv_dtau, waves, sigma);
    State v, z;
    ilu.multiply(z0, v);
    ilu.solve(v, z);
    double norm = 0;
    const double diff = rms_difference(z, z0, norm);
    EXPECT_LT(diff, 1e-10 * norm) << "sigma " << sigma;
  }
}

}  // namespace
}  // namespace dynstab::implicit
