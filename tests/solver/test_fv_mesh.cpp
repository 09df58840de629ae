// Unit tests of the finite-volume mesh: metrics of distorted hexes and prisms, exact
// closure of S_f and G_f (the rigid-motion GCL), face ordering and mesh errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "dynstab/errors.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "test_meshes.hpp"

namespace dynstab::solver {
namespace {

using testing::BoxSpec;
using testing::box_mesh;

FvMesh distorted(bool prisms, CellOrdering ordering = CellOrdering::reverse_cuthill_mckee) {
  BoxSpec s;
  s.nx = 6, s.ny = 5, s.nz = 4;
  s.map = testing::distorted_unit_box(0.08);
  s.prisms = prisms;
  return build_fv_mesh(box_mesh(s), ordering);
}

TEST(FvMesh, VolumesOfDistortedCellsAddUpToTheBoxAndCentroidsToItsCentre) {
  for (bool prisms : {false, true}) {
    const FvMesh m = distorted(prisms);
    EXPECT_EQ(m.n_cells, prisms ? 6 * 5 * 4 + 15 * 4 : 6 * 5 * 4);
    double v = 0, mx = 0, my = 0, mz = 0;
    for (index_t c = 0; c < m.n_cells; ++c) {
      const std::size_t i = static_cast<std::size_t>(c);
      EXPECT_GT(m.volume[i], 0.0);
      v += m.volume[i];
      mx += m.volume[i] * m.cx[i], my += m.volume[i] * m.cy[i], mz += m.volume[i] * m.cz[i];
    }
    EXPECT_NEAR(v, 1.0, 1e-13);
    EXPECT_NEAR(mx, 0.5, 1e-13);
    EXPECT_NEAR(my, 0.5, 1e-13);
    EXPECT_NEAR(mz, 0.5, 1e-13);
  }
}

TEST(FvMesh, AreaVectorsAndTheirMomentsCloseEveryCellToRoundOff) {
  const FvMesh m = distorted(true);
  for (index_t c = 0; c < m.n_cells; ++c) {
    double s[3] = {}, g[3] = {};
    for (index_t e = m.cell_face_offsets[static_cast<std::size_t>(c)]; e < m.cell_face_offsets[static_cast<std::size_t>(c) + 1]; ++e) {
      const index_t ef = m.cell_faces[static_cast<std::size_t>(e)];
      const std::size_t f = static_cast<std::size_t>(ef < 0 ? ~ef : ef);
      const double sg = ef < 0 ? -1.0 : 1.0;
      if (ef < 0) {
        EXPECT_EQ(m.neighbour[f], c);
      } else {
        EXPECT_EQ(m.owner[f], c);
      }
      s[0] += sg * m.sx[f], s[1] += sg * m.sy[f], s[2] += sg * m.sz[f];
      g[0] += sg * m.gx[f], g[1] += sg * m.gy[f], g[2] += sg * m.gz[f];
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s[k], 0.0, 1e-16);
      EXPECT_NEAR(g[k], 0.0, 1e-16);
    }
  }
}

TEST(FvMesh, FaceMomentIsTheExactIntegralOfRCrossN) {
  // For a planar face, ∫ r × n dA = x_f × S_f; on the undistorted box every face is planar.
  BoxSpec s;
  s.nx = 3, s.ny = 2, s.nz = 2;
  s.map = [](double a, double b, double c) { return Eigen::Vector3d(2 * a + 1, b - 3, 0.5 * c); };
  const FvMesh m = build_fv_mesh(box_mesh(s));
  const index_t ni = m.n_interior_faces;
  for (index_t f = ni; f < m.n_faces; ++f) {
    const std::size_t i = static_cast<std::size_t>(f), b = static_cast<std::size_t>(f - ni);
    const Eigen::Vector3d x(m.bcx[b], m.bcy[b], m.bcz[b]), sv(m.sx[i], m.sy[i], m.sz[i]);
    const Eigen::Vector3d g = x.cross(sv);
    EXPECT_NEAR(m.gx[i], g.x(), 1e-14);
    EXPECT_NEAR(m.gy[i], g.y(), 1e-14);
    EXPECT_NEAR(m.gz[i], g.z(), 1e-14);
  }
  for (index_t f = 0; f < ni; ++f) EXPECT_NEAR(m.weight[static_cast<std::size_t>(f)], 0.5, 1e-14);
}

TEST(FvMesh, OrdersFacesByOwnerAndKeepsAPermutationOfTheCells) {
  for (CellOrdering o : {CellOrdering::reverse_cuthill_mckee, CellOrdering::as_given}) {
    const FvMesh m = distorted(true, o);
    std::vector<index_t> p = m.cell_from_mesh;
    std::sort(p.begin(), p.end());
    for (index_t c = 0; c < m.n_cells; ++c) EXPECT_EQ(p[static_cast<std::size_t>(c)], c);
    for (index_t f = 0; f < m.n_interior_faces; ++f) {
      const std::size_t i = static_cast<std::size_t>(f);
      EXPECT_LT(m.owner[i], m.neighbour[i]);
      if (f > 0) {
        EXPECT_TRUE(m.owner[i - 1] < m.owner[i] || (m.owner[i - 1] == m.owner[i] && m.neighbour[i - 1] < m.neighbour[i]));
      }
    }
    // Interior faces of a 6x5x4 box with 15 split columns: 3 per direction minus the surface,
    // plus one diagonal face per prism pair.
    EXPECT_EQ(m.n_interior_faces, 5 * 5 * 4 + 6 * 4 * 4 + 6 * 5 * 3 + 15 * 4 + 15 * 3);
    ASSERT_EQ(m.patches.size(), 6u);
    EXPECT_EQ(m.patches[0].family, "xmin");
    EXPECT_EQ(m.patches[0].n_faces(), 5 * 4);
    EXPECT_EQ(m.patches[4].n_faces(), 30 + 15);
  }
}

TEST(FvMesh, RejectsAnOpenBoundaryAndAnInvertedCell) {
  BoxSpec s;
  s.nx = s.ny = s.nz = 2;
  mesh::UnstructuredMesh open = box_mesh(s);
  open.patches.pop_back();
  EXPECT_THROW(build_fv_mesh(open), CheckError);
  mesh::UnstructuredMesh inverted = box_mesh(s);
  std::swap(inverted.cell_nodes[0], inverted.cell_nodes[4]);  // turn cell 0 inside out
  std::swap(inverted.cell_nodes[1], inverted.cell_nodes[5]);
  std::swap(inverted.cell_nodes[2], inverted.cell_nodes[6]);
  std::swap(inverted.cell_nodes[3], inverted.cell_nodes[7]);
  EXPECT_THROW(build_fv_mesh(inverted), CheckError);
}

}  // namespace
}  // namespace dynstab::solver
