// Domain decomposition of the residual (mesh::extract_part): each part of a METIS partition,
// a mesh of its own cells and two halo layers, gives its own cells the residual, the wave
// speeds of the whole mesh, the reference being the serial evaluation.
// The order of each cell's face sums differs between the two meshes, so the match is to
// round-off (1e-12 of the largest value), not bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dynstab/mesh_metrics.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/mesh_partition.hpp"
#include "dynstab/solver/fv_mesh.hpp"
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

/// The finned test body, its faces, cell graph and FvMesh, and the FvMesh cell of each mesh cell.
struct WholeMesh {
  mesh::UnstructuredMesh mesh;
  mesh::MeshFaces faces;
  mesh::CellGraph graph;
  FvMesh fv;
  std::vector<index_t> fv_of_mesh;
  WholeMesh() {
    implicit::testing::BodySpec spec;
    spec.fins = true;
    mesh = implicit::testing::body_mesh(spec);
    faces = mesh::build_faces(mesh);
    graph = mesh::cell_graph(mesh.n_cells(), faces.owner, faces.neighbour);
    fv = build_fv_mesh(mesh);
    fv_of_mesh.resize(static_cast<std::size_t>(fv.n_cells));
    for (index_t i = 0; i < fv.n_cells; ++i)
      fv_of_mesh[static_cast<std::size_t>(fv.cell_from_mesh[static_cast<std::size_t>(i)])] = i;
  }
};

/// How far a part's residual on its own cells is from the whole mesh's.
struct OwnCellDifference {
  double any = 0.0;   // largest |Δ(dU/dt)| of any component
  double rho = 0.0;   // of the density alone
  double wave = 0.0;  // largest relative difference of the wave sums Σ λ|S|
};

/// Part `p` of `part` with `layers` halo layers, the whole state u on its cells, its
/// residual against the whole mesh's (`whole`, evaluated at u on `frame`).
OwnCellDifference own_cell_difference(const WholeMesh& w, const std::vector<mesh::index_t>& part, int p, int layers,
                                      const State& u, const Residual& whole, const State& dudt, const FreeStream& fs,
                                      const RigidFrame& frame, mesh::MeshPart* out = nullptr) {
  const mesh::MeshPart mp = mesh::extract_part(w.mesh, w.faces, w.graph, part, p, layers);
  const FvMesh pfv = build_fv_mesh(mp.mesh);
  auto whole_cell = [&](index_t i) {
    const index_t local = pfv.cell_from_mesh[static_cast<std::size_t>(i)];
    return static_cast<std::size_t>(w.fv_of_mesh[static_cast<std::size_t>(mp.global_cell[static_cast<std::size_t>(local)])]);
  };
  State up(pfv.n_cells), pdudt(pfv.n_cells);
  for (index_t i = 0; i < pfv.n_cells; ++i)
    for (int v = 0; v < State::n_vars; ++v) (*up.vars()[v])[static_cast<std::size_t>(i)] = (*u.vars()[v])[whole_cell(i)];
  Residual residual(pfv, fs, Scheme{});
  residual.evaluate(up, frame, pdudt);
  OwnCellDifference d;
  for (index_t i = 0; i < pfv.n_cells; ++i) {
    if (pfv.cell_from_mesh[static_cast<std::size_t>(i)] >= mp.own_cells) continue;  // a halo cell
    const std::size_t g = whole_cell(i), k = static_cast<std::size_t>(i);
    for (int v = 0; v < State::n_vars; ++v) d.any = std::max(d.any, std::abs((*pdudt.vars()[v])[k] - (*dudt.vars()[v])[g]));
    d.rho = std::max(d.rho, std::abs(pdudt.rho[k] - dudt.rho[g]));
    d.wave = std::max(d.wave, std::abs(residual.wave_sum()[k] - whole.wave_sum()[g]) / whole.wave_sum()[g]);
  }
  if (out) *out = mp;
  return d;
}

class PartResidual : public ::testing::TestWithParam<int> {};

TEST_P(PartResidual, EqualsTheWholeMeshResidualOnTheOwnCells) {
  const int n_parts = GetParam();
  const WholeMesh w;
  const std::vector<mesh::index_t> part = mesh::partition_cells(w.graph, n_parts);
  const FreeStream fs{1.89, Gas{1.4}};
  const RigidFrame frame = RigidFrame::attitude(5.0 * std::numbers::pi / 180.0, 0.0, Eigen::Vector3d(1.5, 0, 0));
  const State u = wavy_state(w.fv, fs);
  Residual residual(w.fv, fs, Scheme{});
  State dudt(w.fv.n_cells);
  residual.evaluate(u, frame, dudt);
  const double scale = max_abs(dudt);

  index_t own_total = 0;
  for (int p = 0; p < n_parts; ++p) {
    mesh::MeshPart mp;
    const OwnCellDifference d = own_cell_difference(w, part, p, 2, u, residual, dudt, fs, frame, &mp);
    own_total += mp.own_cells;
    ASSERT_EQ(mp.layer_end.size(), 3u);
    EXPECT_LT(mp.layer_end[0], mp.layer_end[1]);  // a part of several has a halo
    EXPECT_LT(d.any, 1e-12 * scale) << "part " << p << " of " << n_parts;
    EXPECT_LT(d.wave, 1e-12) << "part " << p << " of " << n_parts;
  }
  EXPECT_EQ(own_total, w.mesh.n_cells());
  // With one layer the own cells next to the halo's end see the cut (the gradients of the
  // layer-1 cells lack their neighbours): the second layer is needed.
  const OwnCellDifference thin = own_cell_difference(w, part, 0, 1, u, residual, dudt, fs, frame);
  EXPECT_GT(thin.rho, 1e-9 * scale);  // far above the round-off of the two-layer match
}

INSTANTIATE_TEST_SUITE_P(TwoAndThreeParts, PartResidual, ::testing::Values(2, 3));

// On a moving mesh (the finned body pitching and rolling about its CG, the rigid motion
// applied on each part): each part's own cells get the whole mesh's residual, the ALE face
// fluxes included, to round-off.
TEST(PartResidual, EqualsTheWholeMeshResidualOnAMovingMesh) {
  const WholeMesh w;
  const std::vector<mesh::index_t> part = mesh::partition_cells(w.graph, 3);
  const FreeStream fs{1.89, Gas{1.4}};
  RigidFrame frame = RigidFrame::attitude(0.1, 0.3, Eigen::Vector3d(1.5, 0, 0));
  frame.omega_body = Eigen::Vector3d(-0.08, 0.05, 0.02);  // rolling and pitching
  const State u = wavy_state(w.fv, fs);
  Residual residual(w.fv, fs, Scheme{});
  State dudt(w.fv.n_cells);
  residual.evaluate(u, frame, dudt);
  const double scale = max_abs(dudt);
  for (int p = 0; p < 3; ++p)
    EXPECT_LT(own_cell_difference(w, part, p, 2, u, residual, dudt, fs, frame).any, 1e-12 * scale) << "part " << p;
}

// Its patches cover the part's boundary: every face of every cell is a face between two
// of its cells or a patch face (Σ over the patches of the enclosed volume = Σ cell volumes).
TEST(MeshPart, IsAClosedMeshWithItsOwnCellsFirst) {
  const WholeMesh w;
  const mesh::UnstructuredMesh& whole = w.mesh;
  const mesh::MeshFaces& faces = w.faces;
  const mesh::CellGraph& graph = w.graph;
  const std::vector<mesh::index_t> part = mesh::partition_cells(graph, 3);
  for (int p = 0; p < 3; ++p) {
    const mesh::MeshPart mp = mesh::extract_part(whole, faces, graph, part, p, 2);
    for (mesh::index_t c = 0; c < mp.own_cells; ++c) EXPECT_EQ(part[static_cast<std::size_t>(mp.global_cell[static_cast<std::size_t>(c)])], p);
    for (std::size_t c = static_cast<std::size_t>(mp.own_cells); c < mp.global_cell.size(); ++c)
      EXPECT_NE(part[mp.global_cell[c]], p);
    double volume = 0.0;
    for (mesh::index_t c = 0; c < mp.mesh.n_cells(); ++c) volume += mesh::cell_metrics(mp.mesh, c).volume;
    EXPECT_NEAR(mesh::boundary_enclosed_volume(mp.mesh), volume, 1e-12 * volume);
    ASSERT_EQ(mp.mesh.patches.back().family, mesh::family_partition);
    const mesh::MeshFaces pf = mesh::build_faces(mp.mesh);  // every patch face outward, none twice
    // In each of the whole mesh's patches the own cells' faces come first (the part's loads).
    ASSERT_EQ(mp.own_patch_faces.size(), whole.patches.size());
    for (std::size_t k = 0; k < whole.patches.size(); ++k)
      for (mesh::index_t f = 0; f < mp.mesh.patches[k].n_faces(); ++f) {
        const mesh::index_t owner = pf.owner[static_cast<std::size_t>(pf.n_internal() + pf.patch_start[k] + f)];
        EXPECT_EQ(owner < mp.own_cells, f < mp.own_patch_faces[k]) << "patch " << k << " face " << f;
      }
  }
  EXPECT_THROW(mesh::extract_part(whole, faces, graph, part, 3, 2), InputError);  // no cell in part 3
  EXPECT_THROW(mesh::extract_part(whole, faces, graph, part, 0, -1), InputError);
}

}  // namespace
}  // namespace dynstab::solver
