// Domain decomposition of the residual (mesh::extract_part): each part of a METIS partition,
// a mesh of its own cells and two halo layers, gives its own cells the residual, the wave
// speeds of the whole mesh, the reference being the serial evaluation.
// The order of each cell's face sums differs between the two meshes, so the match is to
// round-off (1e-12 of the largest value), not bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_partition.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/residual.hpp"
#include "implicit/test_meshes.hpp"

namespace dynstab::solver {
namespace {

// A smooth, non-uniform flow: the limiter is active, every boundary condition is used.
State wavy_state(const FvMesh& fv, const FreeStream& fs) {
  State u = uniform_state(fv.n_cells, fs.inertial(), fs.gas);
  for (std::size_t c = 0; c < u.rho.size(); ++c) {
    const double x = fv.cx[c], y = fv.cy[c], z = fv.cz[c];
    const double f = 1.0 + 0.1 * std::sin(2.1 * x + 0.7 * y) * std::cos(1.3 * z);
    u.rho[c] *= f;
    u.mx[c] *= f * (1.0 + 0.05 * std::sin(3.0 * y));
    u.mz[c] += 0.05 * std::cos(1.7 * x);
    u.energy[c] *= f * f;
  }
  return u;
}

double max_abs(const State& s) {
  double m = 0.0;
  for (int v = 0; v < State::n_vars; ++v)
    for (double x : *s.vars()[v]) m = std::max(m, std::abs(x));
  return m;
}

class PartResidual : public ::testing::TestWithParam<int> {};

TEST_P(PartResidual, EqualsTheWholeMeshResidualOnTheOwnCells) {
  const int n_parts = GetParam();
  implicit::testing::BodySpec spec;
  spec.fins = true;
  const mesh::UnstructuredMesh whole = implicit::testing::body_mesh(spec);
  const mesh::MeshFaces faces = mesh::build_faces(whole);
  const mesh::CellGraph graph = mesh::cell_graph(whole.n_cells(), faces.owner, faces.neighbour);
  const std::vector<mesh::index_t> part = mesh::partition_cells(graph, n_parts);

  const FreeStream fs{1.89, Gas{1.4}};
  const RigidFrame frame = RigidFrame::attitude(5.0 * std::numbers::pi / 180.0, 0.0, Eigen::Vector3d(1.5, 0, 0));
  LoadReference ref;
  ref.cg_body = frame.cg_body;
  const FvMesh fv = build_fv_mesh(whole);
  const State u = wavy_state(fv, fs);
  Residual residual(fv, fs, Scheme{});
  State dudt(fv.n_cells);
  residual.evaluate(u, frame, dudt);
  const double scale = max_abs(dudt);
  std::vector<index_t> fv_of_mesh(static_cast<std::size_t>(fv.n_cells));
  for (index_t i = 0; i < fv.n_cells; ++i) fv_of_mesh[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(i)])] = i;

  index_t own_total = 0;
  for (int p = 0; p < n_parts; ++p) {
    const mesh::MeshPart mp = mesh::extract_part(whole, faces, graph, part, p, 2);
    own_total += mp.own_cells;
    ASSERT_EQ(mp.layer_end.size(), 3u);
    EXPECT_LT(mp.layer_end[0], mp.layer_end[1]);  // a part of several has a halo
    const FvMesh pfv = build_fv_mesh(mp.mesh);
    // The part's state: each cell's value in the whole mesh.
    State up(pfv.n_cells);
    auto whole_cell = [&](index_t i) {
      return fv_of_mesh[static_cast<std::size_t>(mp.global_cell[static_cast<std::size_t>(pfv.cell_from_mesh[static_cast<std::size_t>(i)])])];
    };
    for (index_t i = 0; i < pfv.n_cells; ++i)
      for (int v = 0; v < State::n_vars; ++v)
        (*up.vars()[v])[static_cast<std::size_t>(i)] = (*u.vars()[v])[static_cast<std::size_t>(whole_cell(i))];
    Residual pres(pfv, fs, Scheme{});
    State pdudt(pfv.n_cells);
    pres.evaluate(up, frame, pdudt);
    double worst = 0.0, worst_wave = 0.0;
    for (index_t i = 0; i < pfv.n_cells; ++i) {
      if (pfv.cell_from_mesh[static_cast<std::size_t>(i)] >= mp.own_cells) continue;  // a halo cell
      const index_t g = whole_cell(i);
      for (int v = 0; v < State::n_vars; ++v)
        worst = std::max(worst, std::abs((*pdudt.vars()[v])[static_cast<std::size_t>(i)] -
                                         (*dudt.vars()[v])[static_cast<std::size_t>(g)]));
      const double w = residual.wave_sum()[static_cast<std::size_t>(g)];
      worst_wave = std::max(worst_wave, std::abs(pres.wave_sum()[static_cast<std::size_t>(i)] - w) / w);
    }
    EXPECT_LT(worst, 1e-12 * scale) << "part " << p << " of " << n_parts;
    EXPECT_LT(worst_wave, 1e-12) << "part " << p << " of " << n_parts;
    // With one layer the own cells next to the halo's end see the cut (the gradients of the
    // layer-1 cells lack their neighbours): the second layer is needed.
    if (p == 0) {
      const mesh::MeshPart thin = mesh::extract_part(whole, faces, graph, part, p, 1);
      const FvMesh tfv = build_fv_mesh(thin.mesh);
      State ut(tfv.n_cells), tdudt(tfv.n_cells);
      for (index_t i = 0; i < tfv.n_cells; ++i) {
        const index_t g = fv_of_mesh[static_cast<std::size_t>(thin.global_cell[static_cast<std::size_t>(tfv.cell_from_mesh[static_cast<std::size_t>(i)])])];
        for (int v = 0; v < State::n_vars; ++v) (*ut.vars()[v])[static_cast<std::size_t>(i)] = (*u.vars()[v])[static_cast<std::size_t>(g)];
      }
      Residual tres(tfv, fs, Scheme{});
      tres.evaluate(ut, frame, tdudt);
      double thin_worst = 0.0;
      for (index_t i = 0; i < tfv.n_cells; ++i) {
        if (tfv.cell_from_mesh[static_cast<std::size_t>(i)] >= thin.own_cells) continue;
        const index_t g = fv_of_mesh[static_cast<std::size_t>(thin.global_cell[static_cast<std::size_t>(tfv.cell_from_mesh[static_cast<std::size_t>(i)])])];
        thin_worst = std::max(thin_worst, std::abs(tdudt.rho[static_cast<std::size_t>(i)] - dudt.rho[static_cast<std::size_t>(g)]));
      }
      EXPECT_GT(thin_worst, 1e-9 * scale);  // far above the round-off of the two-layer match
    }
  }
  EXPECT_EQ(own_total, whole.n_cells());
}

INSTANTIATE_TEST_SUITE_P(TwoAndThreeParts, PartResidual, ::testing::Values(2, 3));

// On a moving mesh (the finned body pitching and rolling about its CG, the rigid motion
// applied on each part): each part's own cells get the whole mesh's residual, the ALE face
// fluxes included, to round-off.
TEST(PartResidual, EqualsTheWholeMeshResidualOnAMovingMesh) {
  implicit::testing::BodySpec spec;
  spec.fins = true;
  const mesh::UnstructuredMesh whole = implicit::testing::body_mesh(spec);
  const mesh::MeshFaces faces = mesh::build_faces(whole);
  const mesh::CellGraph graph = mesh::cell_graph(whole.n_cells(), faces.owner, faces.neighbour);
  const std::vector<mesh::index_t> part = mesh::partition_cells(graph, 3);
  const FreeStream fs{1.89, Gas{1.4}};
  RigidFrame frame = RigidFrame::attitude(0.1, 0.3, Eigen::Vector3d(1.5, 0, 0));
  frame.omega_body = Eigen::Vector3d(-0.08, 0.05, 0.02);  // rolling and pitching
  const FvMesh fv = build_fv_mesh(whole);
  const State u = wavy_state(fv, fs);
  Residual residual(fv, fs, Scheme{});
  State dudt(fv.n_cells);
  residual.evaluate(u, frame, dudt);
  const double scale = max_abs(dudt);
  std::vector<index_t> fv_of_mesh(static_cast<std::size_t>(fv.n_cells));
  for (index_t i = 0; i < fv.n_cells; ++i) fv_of_mesh[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(i)])] = i;
  for (int p = 0; p < 3; ++p) {
    const mesh::MeshPart mp = mesh::extract_part(whole, faces, graph, part, p, 2);
    const FvMesh pfv = build_fv_mesh(mp.mesh);
    State up(pfv.n_cells), pdudt(pfv.n_cells);
    auto whole_cell = [&](index_t i) {
      return fv_of_mesh[static_cast<std::size_t>(mp.global_cell[static_cast<std::size_t>(pfv.cell_from_mesh[static_cast<std::size_t>(i)])])];
    };
    for (index_t i = 0; i < pfv.n_cells; ++i)
      for (int v = 0; v < State::n_vars; ++v)
        (*up.vars()[v])[static_cast<std::size_t>(i)] = (*u.vars()[v])[static_cast<std::size_t>(whole_cell(i))];
    Residual pres(pfv, fs, Scheme{});
    pres.evaluate(up, frame, pdudt);
    double worst = 0.0;
    for (index_t i = 0; i < pfv.n_cells; ++i) {
      if (pfv.cell_from_mesh[static_cast<std::size_t>(i)] >= mp.own_cells) continue;
      for (int v = 0; v < State::n_vars; ++v)
        worst = std::max(worst, std::abs((*pdudt.vars()[v])[static_cast<std::size_t>(i)] -
                                         (*dudt.vars()[v])[static_cast<std::size_t>(whole_cell(i))]));
    }
    EXPECT_LT(worst, 1e-12 * scale) << "part " << p;
  }
}

}  // namespace
}  // namespace dynstab::solver
