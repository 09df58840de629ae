// Unit tests of the LU-SGS smoother: its sweeps converge to the solution of the first-order
// Rusanov-split linear system (written out independently here, in inertial axes, with a
// finite-difference Jacobian), on a moving distorted mesh split into several blocks; and
// the result does not depend on the number of threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "dynstab/implicit/lusgs.hpp"
#include "dynstab/solver/flux.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit {
namespace {

using solver::FvMesh;
using solver::Primitive;
using solver::RigidFrame;
using solver::State;

// A smooth non-uniform state (momentum in inertial axes) and right-hand side.
State test_state(const FvMesh& m, const solver::Gas& gas) {
  State u(m.n_cells);
  for (index_t c = 0; c < m.n_cells; ++c) {
    const double x = m.cx[c], y = m.cy[c], z = m.cz[c];
    u.set(c, {1.0 + 0.2 * std::sin(x + 2 * y), 1.5 + 0.3 * std::cos(z), 0.2 * std::sin(3 * x), -0.1 + 0.2 * y,
              (1.0 + 0.3 * std::cos(x - z)) / 1.4},
          gas);
  }
  return u;
}

State test_rhs(const FvMesh& m) {
  State r(m.n_cells);
  for (index_t c = 0; c < m.n_cells; ++c) {
    const double x = m.cx[c], y = m.cy[c], z = m.cz[c];
    r.rho[c] = std::sin(x * y + 1);
    r.mx[c] = std::cos(2 * z) - 0.3;
    r.my[c] = x * z;
    r.mz[c] = std::sin(y - z);
    r.energy[c] = 0.5 + x - y;
  }
  return r;
}

RigidFrame test_frame() {
  RigidFrame f = RigidFrame::attitude(0.2, 0.3, Eigen::Vector3d(0.1, -0.2, 0.05));
  f.omega_body = Eigen::Vector3d(0.1, -0.2, 0.3);
  f.cg_velocity_inertial = Eigen::Vector3d(0.05, 0.0, -0.1);
  return f;
}

// ALE Euler flux of conservative U (inertial axes) through inertial area vector S.
std::array<double, 5> ale_flux(const std::array<double, 5>& u, const Eigen::Vector3d& s, double phi_s, double gamma) {
  const Primitive q{u[0], u[1] / u[0], u[2] / u[0], u[3] / u[0],
                    (gamma - 1) * (u[4] - 0.5 * (u[1] * u[1] + u[2] * u[2] + u[3] * u[3]) / u[0])};
  const solver::FaceFlux f = solver::flux_euler_area(q, s.x(), s.y(), s.z(), s.norm(), phi_s, gamma);
  return {f.mass, f.mom_x, f.mom_y, f.mom_z, f.energy};
}

TEST(LuSgs, SweepsConvergeToTheFirstOrderRusanovLinearSystemOnAMovingMesh) {
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(6, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  const solver::Gas gas{1.4};
  const State u = test_state(m, gas), r = test_rhs(m);
  const RigidFrame frame = test_frame();
  LuSgsSettings s;
  s.sweeps = 60;
  s.dissipation = 1.2;
  s.block_cells = 50;  // five blocks, coupled through the outer iteration
  LuSgs lusgs(m, gas, s);
  lusgs.linearise(u, frame);
  std::vector<double> inv_dtau(m.n_cells);
  for (index_t c = 0; c < m.n_cells; ++c) inv_dtau[c] = lusgs.wave_sum()[c] / (2.0 * 3.0 * m.volume[c]);
  const double a = 0.7;
  State du;
  lusgs.solve(r, inv_dtau, a, du);

  // The system, independently: for each face (S, φ_s in inertial axes), the flux
  //   F_f = ½[F(U_i) + F(U_j)]·S − ½βλ_f (U_j − U_i),  λ_f = max(|U·S − φ_s| + c|S|) at u,
  // boundary faces with a frozen ghost; J·ΔU by central differences of Σ_f ±F_f.
  const double gamma = gas.gamma;
  const Eigen::Vector3d vo = frame.origin_velocity_body();
  auto cons = [&](const State& st, index_t c, const State* d, double eps) {
    std::array<double, 5> v{st.rho[c], st.mx[c], st.my[c], st.mz[c], st.energy[c]};
    if (d) {
      v[0] += eps * d->rho[c], v[1] += eps * d->mx[c], v[2] += eps * d->my[c], v[3] += eps * d->mz[c];
      v[4] += eps * d->energy[c];
    }
    return v;
  };
  auto lambda = [&](const std::array<double, 5>& v, const Eigen::Vector3d& sv, double phi) {
    const Eigen::Vector3d vel(v[1] / v[0], v[2] / v[0], v[3] / v[0]);
    const double p = (gamma - 1) * (v[4] - 0.5 * v[0] * vel.squaredNorm());
    return std::abs(vel.dot(sv) - phi) + std::sqrt(gamma * p / v[0]) * sv.norm();
  };
  auto net_flux = [&](double eps) {
    std::vector<std::array<double, 5>> net(m.n_cells, {0, 0, 0, 0, 0});
    for (index_t f = 0; f < m.n_faces; ++f) {
      const Eigen::Vector3d sb(m.sx[f], m.sy[f], m.sz[f]);
      const double phi = vo.dot(sb) + frame.omega_body.dot(Eigen::Vector3d(m.gx[f], m.gy[f], m.gz[f]));
      const Eigen::Vector3d si = frame.R * sb;
      const index_t i = m.owner[f];
      const bool interior = f < m.n_interior_faces;
      const index_t j = interior ? m.neighbour[f] : i;
      const double lam = std::max(lambda(cons(u, i, nullptr, 0), si, phi), lambda(cons(u, j, nullptr, 0), si, phi));
      const auto ui = cons(u, i, &du, eps);
      const auto uj = interior ? cons(u, j, &du, eps) : cons(u, i, nullptr, 0);  // frozen ghost
      const auto fi = ale_flux(ui, si, phi, gamma), fj = ale_flux(uj, si, phi, gamma);
      for (int k = 0; k < 5; ++k) {
        const double flux = 0.5 * (fi[k] + fj[k]) - 0.5 * s.dissipation * lam * (uj[k] - ui[k]);
        net[i][k] += flux;
        if (interior) net[j][k] -= flux;
      }
    }
    return net;
  };
  const double eps = 1e-6;
  const auto plus = net_flux(eps), minus = net_flux(-eps);
  double err = 0, scale = 0;
  for (index_t c = 0; c < m.n_cells; ++c) {
    const auto dv = cons(du, c, nullptr, 0);
    const auto rv = cons(r, c, nullptr, 0);
    for (int k = 0; k < 5; ++k) {
      const double lhs = m.volume[c] * (inv_dtau[c] + a) * dv[k] + (plus[c][k] - minus[c][k]) / (2 * eps);
      err = std::max(err, std::abs(lhs - m.volume[c] * rv[k]));
      scale = std::max(scale, std::abs(m.volume[c] * rv[k]));
    }
  }
  EXPECT_LT(err, 1e-7 * scale);
}

TEST(LuSgs, GivesTheSameIncrementForAnyNumberOfThreads) {
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(14, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  const solver::Gas gas{1.4};
  const State u = test_state(m, gas), r = test_rhs(m);
  LuSgsSettings s;
  s.sweeps = 2;
  s.block_cells = 700;  // four blocks
  std::vector<State> du(2);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    LuSgs lusgs(m, gas, s);
    lusgs.linearise(u, test_frame());
    std::vector<double> inv_dtau(m.n_cells, 0.5);
    lusgs.solve(r, inv_dtau, 0.0, du[threads - 1]);
  }
  omp_set_num_threads(omp_get_num_procs());
  for (int v = 0; v < State::n_vars; ++v) EXPECT_EQ(*du[0].vars()[v], *du[1].vars()[v]);
}

}  // namespace
}  // namespace dynstab::implicit
