// Mesh metrics and face topology: exact volumes, closure and the divergence theorem on
// hand-built meshes (box, randomly distorted box, cylinder with prisms on the axis).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "test_meshes.hpp"

namespace dynstab::mesh {
namespace {

using test::box_mesh;
using test::distorted_box_mesh;
using test::ring_mesh;

double sum_of_cell_volumes(const UnstructuredMesh& m) {
  double v = 0.0;
  for (index_t c = 0; c < m.n_cells(); ++c) v += cell_metrics(m, c).volume;
  return v;
}

void expect_every_cell_closed(const UnstructuredMesh& m) {
  double worst = 0.0;
  for (index_t c = 0; c < m.n_cells(); ++c) {
    const CellMetrics cm = cell_metrics(m, c);
    worst = std::max(worst, cm.closure.norm() / cm.area_sum);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(MeshMetrics, BoxCellVolumesAndCentresAreExact) {
  const double hx = 0.5, hy = 0.25, hz = 2.0;
  const auto m = box_mesh(4, 3, 2, [&](int i, int j, int k) {
    return std::array<double, 3>{hx * i, hy * j, hz * k};
  });
  for (index_t c = 0; c < m.n_cells(); ++c) {
    const CellMetrics cm = cell_metrics(m, c);
    EXPECT_NEAR(cm.volume, hx * hy * hz, 1e-15);
    const int i = c % 4, j = (c / 4) % 3, k = c / 12;
    EXPECT_NEAR(cm.centre.x(), hx * (i + 0.5), 1e-14);
    EXPECT_NEAR(cm.centre.y(), hy * (j + 0.5), 1e-14);
    EXPECT_NEAR(cm.centre.z(), hz * (k + 0.5), 1e-14);
  }
  EXPECT_NEAR(boundary_enclosed_volume(m), 2.0 * 0.75 * 4.0, 1e-13);
}

TEST(MeshMetrics, WarpedHexVolumeIsThatOfItsTriangulatedFaces) {
  // Unit cube with node 6 raised by δ: the top quad warps; the side faces through node 6
  // stay planar (x = 1, y = 1). Under the 4-triangle fan about the top face's node mean
  // the top surface's mean height is 1 + δ/4, so V = 1 + δ/4.
  auto m = box_mesh(1, 1, 1);
  const double delta = 0.3;
  m.z[7] += delta;  // node (1, 1, 1) of the box numbering = local node 6 of the hex
  ASSERT_EQ(m.cell_nodes[6], 7);
  EXPECT_NEAR(cell_metrics(m, 0).volume, 1.0 + delta / 4.0, 1e-15);
  EXPECT_NEAR(boundary_enclosed_volume(m), 1.0 + delta / 4.0, 1e-15);
  // Its face area vector is ½ d1 × d2 of the diagonals, whatever node the face starts at.
  const std::array<index_t, 4> top{4, 5, 7, 6}, top_rotated{7, 6, 4, 5};
  const Vec3 s = face_metrics(m, top).area, s2 = face_metrics(m, top_rotated).area;
  const Vec3 d1 = node_position(m, 7) - node_position(m, 4);
  const Vec3 d2 = node_position(m, 6) - node_position(m, 5);
  EXPECT_NEAR((s - 0.5 * d1.cross(d2)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s - s2).norm(), 0.0, 1e-15);
}

TEST(MeshMetrics, EveryCellOfADistortedBoxIsClosed) {
  expect_every_cell_closed(distorted_box_mesh(6, 5, 4, 0.2, 1));
}

TEST(MeshMetrics, EveryCellOfTheRingIsClosed) { expect_every_cell_closed(ring_mesh(12, 3, 4)); }

TEST(MeshMetrics, DistortedBoxCellVolumesSumToTheBoundaryEnclosedVolume) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto m = distorted_box_mesh(7, 6, 5, 0.25, seed, 1.0, 0.7, 1.3);
    const double v_cells = sum_of_cell_volumes(m);
    const double v_boundary = boundary_enclosed_volume(m);
    EXPECT_NEAR(v_cells, v_boundary, 1e-10 * v_boundary) << "seed " << seed;
    // Far from the origin the identity still holds to round-off.
    auto shifted = m;
    for (auto& x : shifted.x) x += 1000.0;
    EXPECT_NEAR(sum_of_cell_volumes(shifted), v_boundary, 1e-10 * v_boundary);
    EXPECT_NEAR(boundary_enclosed_volume(shifted), v_boundary, 1e-10 * v_boundary);
  }
}

TEST(MeshMetrics, RingVolumeIsThatOfTheInscribedPolygonPrism) {
  const int n_theta = 16;
  const auto m = ring_mesh(n_theta, 4, 3, 1.5, 2.5);
  const double exact = test::ring_volume(n_theta, 1.5, 2.5);
  EXPECT_NEAR(sum_of_cell_volumes(m), exact, 1e-13 * exact);
  EXPECT_NEAR(boundary_enclosed_volume(m), exact, 1e-13 * exact);
  for (index_t c = 0; c < m.n_cells(); ++c) EXPECT_GT(cell_metrics(m, c).volume, 0.0);
}

TEST(MeshMetrics, ScaledJacobianIsOneForACubeAndCosShearForASheardBox) {
  const auto cube = box_mesh(2, 2, 2);
  for (index_t c = 0; c < cube.n_cells(); ++c) EXPECT_NEAR(scaled_jacobian(cube, c), 1.0, 1e-15);
  const double phi = 0.3;
  const auto sheared = box_mesh(2, 2, 2, [&](int i, int j, int k) {
    return std::array<double, 3>{i + std::tan(phi) * j, double(j), double(k)};
  });
  for (index_t c = 0; c < sheared.n_cells(); ++c)
    EXPECT_NEAR(scaled_jacobian(sheared, c), std::cos(phi), 1e-14);
}

TEST(MeshMetrics, ScaledJacobianOfAnEquilateralRightPrismIsOne) {
  UnstructuredMesh m;
  const double s3 = std::sqrt(3.0);
  const double px[] = {0, 0, 0, 1, 1, 1}, py[] = {0, 1, 0.5, 0, 1, 0.5},
               pz[] = {0, 0, s3 / 2, 0, 0, s3 / 2};
  // Bottom at x = 0: (0,0,0), (0,1,0), (0,½,√3/2): counter-clockwise seen from +x.
  for (int i = 0; i < 6; ++i) {
    m.x.push_back(px[i]);
    m.y.push_back(py[i]);
    m.z.push_back(pz[i]);
  }
  test::add_cell(m, {0, 1, 2, 3, 4, 5});
  EXPECT_NEAR(scaled_jacobian(m, 0), 1.0, 1e-15);
  EXPECT_NEAR(cell_metrics(m, 0).volume, s3 / 4.0, 1e-15);
  std::swap(m.cell_nodes[1], m.cell_nodes[2]);  // bottom clockwise, top untouched: inverted
  std::swap(m.cell_nodes[4], m.cell_nodes[5]);
  EXPECT_LT(scaled_jacobian(m, 0), 0.0);
  EXPECT_LT(cell_metrics(m, 0).volume, 0.0);
}

TEST(MeshFaces, BoxFacesAreOrderedByOwnerThenNeighbourAndPointFromOwnerToNeighbour) {
  const int nx = 4, ny = 3, nz = 2;
  const auto m = distorted_box_mesh(nx, ny, nz, 0.15, 7);
  const MeshFaces f = build_faces(m);
  const index_t n_internal = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1);
  const index_t n_boundary = 2 * (ny * nz + nx * nz + nx * ny);
  ASSERT_EQ(f.n_internal(), n_internal);
  ASSERT_EQ(f.n_faces(), n_internal + n_boundary);
  ASSERT_EQ(f.patch_start.size(), m.patches.size() + 1);
  const MeshGeometry g = compute_geometry(m, f);
  for (index_t i = 0; i < n_internal; ++i) {
    EXPECT_LT(f.owner[i], f.neighbour[i]);
    if (i > 0) {
      EXPECT_TRUE(f.owner[i - 1] < f.owner[i] ||
                  (f.owner[i - 1] == f.owner[i] && f.neighbour[i - 1] < f.neighbour[i]));
    }
    const Vec3 d(g.cell_cx[f.neighbour[i]] - g.cell_cx[f.owner[i]],
                 g.cell_cy[f.neighbour[i]] - g.cell_cy[f.owner[i]],
                 g.cell_cz[f.neighbour[i]] - g.cell_cz[f.owner[i]]);
    EXPECT_GT(d.dot(Vec3(g.face_sx[i], g.face_sy[i], g.face_sz[i])), 0.0);
  }
  // Boundary faces are the patches' faces, in order, owned by the cell they bound.
  for (std::size_t p = 0; p < m.patches.size(); ++p) {
    const Patch& patch = m.patches[p];
    ASSERT_EQ(f.patch_start[p + 1] - f.patch_start[p], patch.n_faces());
    for (index_t k = 0; k < patch.n_faces(); ++k) {
      const index_t face = n_internal + f.patch_start[p] + k;
      const auto nodes = f.nodes(face);
      EXPECT_TRUE(std::equal(nodes.begin(), nodes.end(),
                             patch.face_nodes.begin() + patch.face_offsets[k]));
      const index_t* cn = m.cell_nodes.data() + m.cell_offsets[f.owner[face]];
      for (index_t n : nodes) EXPECT_NE(std::find(cn, cn + 8, n), cn + 8);
    }
  }
  // Gauss on the face list: Σ over each cell's faces of ±S_f vanishes, Σ V = enclosed.
  std::vector<Vec3> closure(static_cast<std::size_t>(m.n_cells()), Vec3::Zero());
  for (index_t i = 0; i < f.n_faces(); ++i) {
    const Vec3 s(g.face_sx[i], g.face_sy[i], g.face_sz[i]);
    closure[f.owner[i]] += s;
    if (i < n_internal) closure[f.neighbour[i]] -= s;
  }
  for (const Vec3& c : closure) EXPECT_LT(c.norm(), 1e-13);
  const double v = std::accumulate(g.cell_volume.begin(), g.cell_volume.end(), 0.0);
  EXPECT_NEAR(v, boundary_enclosed_volume(m), 1e-12 * v);
}

TEST(MeshFaces, RingFacesIncludeTrianglesAndEveryCellFaceOnce) {
  const int n_theta = 10, n_r = 3, n_x = 4;
  const auto m = ring_mesh(n_theta, n_r, n_x, 1.0, 2.0, true);
  const MeshFaces f = build_faces(m);
  index_t n_cell_faces = 0;
  for (index_t c = 0; c < m.n_cells(); ++c) n_cell_faces += m.cell_size(c) == 8 ? 6 : 5;
  EXPECT_EQ(2 * f.n_internal() + (f.n_faces() - f.n_internal()), n_cell_faces);
  index_t n_tri = 0;
  for (index_t i = 0; i < f.n_faces(); ++i) n_tri += f.nodes(i).size() == 3;
  EXPECT_EQ(n_tri, n_theta * (n_x + 1));  // between axial layers and at both ends
}

TEST(MeshFaces, LocalFacesGiveEachFaceInItsOwnerAndNeighbourOrder) {
  const auto m = ring_mesh(8, 2, 3, 1.0, 2.0, true);  // hexes and prisms
  const MeshFaces f = build_faces(m);
  ASSERT_EQ(f.owner_local_face.size(), static_cast<std::size_t>(f.n_faces()));
  ASSERT_EQ(f.neighbour_local_face.size(), static_cast<std::size_t>(f.n_internal()));
  // Nodes of local face k of cell c, in the cell's outward order.
  auto cell_face = [&](index_t c, int k) {
    const LocalFace& lf = local_faces(m.cell_size(c))[static_cast<std::size_t>(k)];
    std::vector<index_t> v;
    for (int i = 0; i < lf.n_nodes; ++i) v.push_back(m.cell_nodes[m.cell_offsets[c] + lf.nodes[i]]);
    return v;
  };
  for (index_t i = 0; i < f.n_faces(); ++i) {
    const auto nodes = f.nodes(i);
    std::vector<index_t> own = cell_face(f.owner[i], f.owner_local_face[i]);
    ASSERT_EQ(own.size(), nodes.size());
    // A patch face may start at another node of the owner's face.
    std::rotate(own.begin(), std::find(own.begin(), own.end(), nodes[0]), own.end());
    EXPECT_TRUE(std::equal(own.begin(), own.end(), nodes.begin())) << "face " << i;
    if (i < f.n_internal()) {
      std::vector<index_t> nei = cell_face(f.neighbour[i], f.neighbour_local_face[i]);
      std::reverse(nei.begin(), nei.end());  // the neighbour lists the face inward
      std::rotate(nei.begin(), std::find(nei.begin(), nei.end(), nodes[0]), nei.end());
      EXPECT_TRUE(std::equal(nei.begin(), nei.end(), nodes.begin())) << "face " << i;
    }
  }
}

TEST(MeshFaces, RejectsABoundaryFaceInNoPatch) {
  auto m = box_mesh(2, 2, 2);
  m.patches.erase(m.patches.begin() + 3);  // drop ymax
  try {
    build_faces(m);
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("4 boundary faces are in no patch"), std::string::npos)
        << e.what();
  }
}

TEST(MeshFaces, RejectsAPatchFaceOrderedIntoTheDomain) {
  auto m = box_mesh(2, 2, 2);
  Patch& zmax = m.patches[5];
  std::reverse(zmax.face_nodes.begin() + zmax.face_offsets[1],
               zmax.face_nodes.begin() + zmax.face_offsets[2]);
  try {
    build_faces(m);
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("patch 'zmax' face 1 is ordered into the domain"),
              std::string::npos)
        << e.what();
  }
}

TEST(MeshFaces, RejectsAPatchFaceThatIsNoCellFace) {
  auto m = box_mesh(2, 2, 2);
  test::add_face(m.patches[0], {9, 10, 13, 12});  // in the plane z = 1, inside the box
  try {
    build_faces(m);
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("patch 'xmin' face 4 is not a boundary face"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dynstab::mesh
