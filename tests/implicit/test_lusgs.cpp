// Unit tests of the LU-SGS smoother: its sweeps converge to the solution of the first-order
// Rusanov-split and central-upwind linear systems (written out independently here, in
// inertial axes, with a finite-difference Jacobian), on a moving distorted mesh split into
// several blocks; and the result does not depend on the number of threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "dynstab/errors.hpp"
#include "dynstab/implicit/cell_lines.hpp"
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

// max |[V(1/Δτ + a) + J] ΔU − V r| / max |V r| of the increment that LU-SGS with settings s
// gives on mesh m, with the first-order system of its operator written out independently (in
// inertial axes, J by central differences of the face fluxes), S from cell i to cell j:
//   rusanov         F_f = ½[F(U_i) + F(U_j)]·S − ½βλ_f (U_j − U_i),  λ_f = max(|U·S − φ_s| + c|S|) at u;
//   central_upwind  F_f = α F(U_i)·S + (1 − α) F(U_j)·S + ω (U_j − U_i),  α = a+/(a+ − a−),
//                   ω = a+a−/(a+ − a−), a+ = max(U·S − φ_s + c|S|, 0), a− = min(U·S − φ_s − c|S|, 0)
//                   over the two cells at u (the KNP speeds, paper Eq. 2.8, frozen);
// boundary faces with a frozen ghost (and the Rusanov split, β = 1 for central_upwind).
// `system` the operator whose system is written out (default: the one LU-SGS uses).
double linear_system_error(const FvMesh& m, const LuSgsSettings& s, std::optional<LuSgsOperator> system = {}) {
  const LuSgsOperator op = system.value_or(s.op);
  const solver::Gas gas{1.4};
  const State u = test_state(m, gas), r = test_rhs(m);
  const RigidFrame frame = test_frame();
  LuSgs lusgs(m, gas, s);
  lusgs.linearise(u, frame);
  std::vector<double> inv_dtau(m.n_cells);
  for (index_t c = 0; c < m.n_cells; ++c) inv_dtau[c] = lusgs.wave_sum()[c] / (2.0 * 3.0 * m.volume[c]);
  const double a = 0.7;
  State du;
  lusgs.solve(r, inv_dtau, a, du);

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
      double alpha = 0.5, omega = -0.5 * lam * (op == LuSgsOperator::rusanov ? s.dissipation : 1.0);
      if (op == LuSgsOperator::central_upwind && interior) {
        const auto speeds = [&](index_t c) {
          const auto v = cons(u, c, nullptr, 0);
          const Eigen::Vector3d vel(v[1] / v[0], v[2] / v[0], v[3] / v[0]);
          const double cs = std::sqrt(gamma * (gamma - 1) * (v[4] - 0.5 * v[0] * vel.squaredNorm()) / v[0]) * si.norm();
          return std::pair{vel.dot(si) - phi + cs, vel.dot(si) - phi - cs};
        };
        const auto [pi, mi] = speeds(i);
        const auto [pj, mj] = speeds(j);
        const double ap = std::max({pi, pj, 0.0}), am = std::min({mi, mj, 0.0});
        alpha = ap / (ap - am), omega = ap * am / (ap - am);
      }
      for (int k = 0; k < 5; ++k) {
        const double flux = alpha * fi[k] + (1 - alpha) * fj[k] + omega * (uj[k] - ui[k]);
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
  return err / scale;
}

// ni × nj × nk cells of dx × dy × dz about the origin, interior nodes moved by a smooth warp
// of `warp` times the local spacing (so the cells stay stretched the same way).
mesh::UnstructuredMesh stretched_box(int ni, int nj, int nk, Eigen::Vector3d spacing, double warp) {
  testing::Block b;
  b.ni = ni, b.nj = nj, b.nk = nk;
  const Eigen::Vector3d half(ni * spacing.x() / 2, nj * spacing.y() / 2, nk * spacing.z() / 2);
  b.position = [=](int i, int j, int k) {
    Eigen::Vector3d p = Eigen::Vector3d(i * spacing.x(), j * spacing.y(), k * spacing.z()) - half;
    if (i > 0 && i < ni && j > 0 && j < nj && k > 0 && k < nk) {
      const double a = 1.0 * i / ni, c = 1.0 * j / nj, e = 1.0 * k / nk, pi = std::numbers::pi;
      p += warp * Eigen::Vector3d(spacing.x() * std::sin(pi * c + 0.3) * std::cos(pi * e),
                                  spacing.y() * std::sin(pi * e + 0.7) * std::cos(pi * a),
                                  spacing.z() * std::sin(pi * a + 1.1) * std::cos(pi * c));
    }
    return p;
  };
  b.side_family = {"farfield", "farfield", "farfield", "farfield", "farfield", "farfield"};
  return testing::block_mesh(b);
}

TEST(LuSgs, SweepsConvergeToTheFirstOrderRusanovLinearSystemOnAMovingMesh) {
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(6, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  LuSgsSettings s;
  s.op = LuSgsOperator::rusanov;
  s.sweeps = 60;
  s.dissipation = 1.2;
  s.block_cells = 50;  // five blocks, coupled through the outer iteration
  EXPECT_LT(linear_system_error(m, s), 1e-7);
}

// The default operator: the residual's own first-order KNP flux, its 5×5 diagonal blocks
// solved in closed form (one flux Jacobian shifted, operator_blocks.hpp).
TEST(LuSgs, SweepsConvergeToTheFirstOrderCentralUpwindLinearSystemOnAMovingMesh) {
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(6, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  LuSgsSettings s;
  EXPECT_EQ(s.op, LuSgsOperator::central_upwind);
  s.sweeps = 60;
  s.block_cells = 50;
  EXPECT_LT(linear_system_error(m, s), 1e-7);
  // The Rusanov split's system is another one: the check can fail.
  EXPECT_GT(linear_system_error(m, s, LuSgsOperator::rusanov), 1e-3);
}

// Cells 1 × 0.02 × 0.1: the faces normal to y are 50 times the x faces, those normal to z
// 10 times. Every line must be one j column (the largest faces, straight on), in order.
TEST(CellLines, RunAcrossTheLargestFacesOfStretchedCellsStraightOn) {
  const int ni = 5, nj = 9, nk = 4;
  const FvMesh m = solver::build_fv_mesh(stretched_box(ni, nj, nk, {1.0, 0.02, 0.1}, 0.2));
  const CellLines lines = find_cell_lines(m, 4.0);
  ASSERT_EQ(lines.n_lines(), ni * nk);
  EXPECT_EQ(lines.longest, nj);
  EXPECT_EQ(lines.cells_in_lines(), m.n_cells);
  for (index_t l = 0; l < lines.n_lines(); ++l) {
    ASSERT_EQ(lines.offsets[l + 1] - lines.offsets[l], nj);
    const index_t c0 = lines.cells[lines.offsets[l]];
    for (index_t p = lines.offsets[l] + 1; p < lines.offsets[l + 1]; ++p) {
      const index_t c = lines.cells[p], prev = lines.cells[p - 1];
      EXPECT_NEAR(m.cx[c], m.cx[c0], 0.3);   // same i (Δx = 1; the warp moves nodes by ≤ 0.2)
      EXPECT_NEAR(m.cz[c], m.cz[c0], 0.03);  // same k (Δz = 0.1)
      EXPECT_NEAR(std::abs(m.cy[c] - m.cy[prev]), 0.02, 0.01);  // the next j
      const index_t entry = lines.link_to_previous[p];
      const index_t f = entry >= 0 ? entry : ~entry;
      EXPECT_EQ(entry >= 0 ? m.neighbour[f] : m.owner[f], prev);
    }
  }
  // Isotropic cells: no lines.
  const FvMesh iso = solver::build_fv_mesh(testing::warped_box(5, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  const CellLines none = find_cell_lines(iso, 4.0);
  EXPECT_EQ(none.n_lines(), iso.n_cells);
  EXPECT_EQ(none.cells_in_lines(), 0);
  EXPECT_THROW(find_cell_lines(iso, 1.0), InputError);
}

// One line through every cell: one symmetric sweep is the block-tridiagonal solve, exact;
// point sweeps are not (the check that the error measure can fail).
TEST(LuSgs, OneLineSweepSolvesAMeshThatIsOneLineExactly) {
  const FvMesh m = solver::build_fv_mesh(stretched_box(1, 12, 1, {1.0, 0.05, 1.0}, 0.0));
  LuSgsSettings s;
  s.op = LuSgsOperator::rusanov;  // the line sweeps' operator
  s.sweeps = 1;
  s.dissipation = 1.2;
  s.line_aspect = 4.0;
  EXPECT_LT(linear_system_error(m, s), 1e-8);
  s.line_aspect = 0.0;
  EXPECT_GT(linear_system_error(m, s), 1e-3);
}

TEST(LuSgs, LineSweepsConvergeToTheSameSystemAndFasterOnStretchedCells) {
  const FvMesh m = solver::build_fv_mesh(stretched_box(6, 8, 5, {1.0, 0.02, 0.1}, 0.3));
  LuSgsSettings s;
  s.op = LuSgsOperator::rusanov;
  s.dissipation = 1.2;
  s.block_cells = 70;  // several blocks of lines, coupled through the outer iteration
  s.line_aspect = 4.0;
  s.sweeps = 40;
  EXPECT_LT(linear_system_error(m, s), 1e-7);
  // Two sweeps: lines across the strong (y) coupling against point sweeps.
  s.sweeps = 2;
  const double lines = linear_system_error(m, s);
  s.line_aspect = 0.0;
  const double points = linear_system_error(m, s);
  EXPECT_LT(lines, 0.1 * points) << "lines " << lines << ", points " << points;
}

// Where no cell is stretched every line is one cell, and the line sweeps are the point
// sweeps (the same order, blocks and splitting; round-off apart).
TEST(LuSgs, LineSweepsWithoutLinesAreThePointSweeps) {
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(9, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  const solver::Gas gas{1.4};
  const State u = test_state(m, gas), r = test_rhs(m);
  std::vector<double> inv_dtau(m.n_cells, 0.5);
  std::vector<State> du(2);
  for (int k = 0; k < 2; ++k) {
    LuSgsSettings s;
    s.op = LuSgsOperator::rusanov;
    s.sweeps = 3;
    s.block_cells = 200;  // four blocks
    s.line_aspect = k == 0 ? 0.0 : 4.0;
    LuSgs lusgs(m, gas, s);
    if (k == 1) {
      ASSERT_EQ(lusgs.lines().cells_in_lines(), 0);
    }
    lusgs.linearise(u, test_frame());
    lusgs.solve(r, inv_dtau, 0.3, du[k]);
  }
  double largest = 0;
  for (int v = 0; v < State::n_vars; ++v)
    for (const double x : *du[0].vars()[v]) largest = std::max(largest, std::abs(x));
  ASSERT_GT(largest, 0.0);
  EXPECT_LT(testing::max_deviation(du[1], du[0]), 1e-12 * largest);
}

// The increments of one and of two threads with settings s on mesh m must be bitwise equal.
void expect_the_same_increment_for_one_and_two_threads(const FvMesh& m, const LuSgsSettings& s) {
  const solver::Gas gas{1.4};
  const State u = test_state(m, gas), r = test_rhs(m);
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

TEST(LuSgs, GivesTheSameIncrementForAnyNumberOfThreads) {
  LuSgsSettings s;
  s.sweeps = 2;
  s.block_cells = 700;  // four blocks
  expect_the_same_increment_for_one_and_two_threads(
      solver::build_fv_mesh(testing::warped_box(14, 1.0, 0.3, mesh::PatchKind::farfield, "farfield")), s);
}

TEST(LuSgs, LineSweepsGiveTheSameIncrementForAnyNumberOfThreads) {
  LuSgsSettings s;
  s.op = LuSgsOperator::rusanov;
  s.sweeps = 2;
  s.block_cells = 200;  // five blocks of lines
  s.line_aspect = 4.0;
  expect_the_same_increment_for_one_and_two_threads(solver::build_fv_mesh(stretched_box(10, 12, 8, {1.0, 0.02, 0.1}, 0.3)), s);
}

// The [solver] keys as every implicit solve of a case applies them (stage_solve, stage_motion).
TEST(LuSgs, TakesItsBlocksLinesAndOperatorFromTheSolverTable) {
  solver::SolverConfig c;
  EXPECT_EQ(lusgs_settings(c, 1000).block_cells, 1000);  // the default 262 144, capped at the mesh
  EXPECT_EQ(lusgs_settings(c, 1000).line_aspect, 0.0);   // point sweeps
  EXPECT_EQ(lusgs_settings(c, 1000).op, LuSgsOperator::central_upwind);
  c.lusgs_operator = LuSgsOperator::rusanov;
  EXPECT_EQ(lusgs_settings(c, 1000).op, LuSgsOperator::rusanov);
  c.lusgs_block_cells = 300;
  c.lusgs_line_aspect = 4.0;
  EXPECT_EQ(lusgs_settings(c, 1000).block_cells, 300);
  EXPECT_EQ(lusgs_settings(c, 1000).line_aspect, 4.0);
  c.lusgs_block_cells = 0;  // one block
  EXPECT_EQ(lusgs_settings(c, 1000).block_cells, 1000);
  // The line sweeps are the Rusanov split's: with the other operator they are refused.
  c.lusgs_operator = LuSgsOperator::central_upwind;
  const FvMesh m = solver::build_fv_mesh(testing::warped_box(3, 1.0, 0.3, mesh::PatchKind::farfield, "farfield"));
  EXPECT_THROW(LuSgs(m, solver::Gas{1.4}, lusgs_settings(c, m.n_cells)), InputError);
}

}  // namespace
}  // namespace dynstab::implicit
