// Mesh quality report: known values on cubes, sheared, stretched and elongated boxes, and
// rejection of inverted cells by index.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_quality.hpp"
#include "test_meshes.hpp"

namespace dynstab::mesh {
namespace {

using test::box_mesh;

TEST(MeshQuality, CubesAreOrthogonalUnskewedAndHaveUnitJacobianAspectAndGrowth) {
  const auto m = box_mesh(3, 3, 3);
  const MeshQuality q = compute_quality(m);
  EXPECT_EQ(q.n_cells, 27);
  EXPECT_EQ(q.n_hexa, 27);
  EXPECT_EQ(q.n_penta, 0);
  EXPECT_NEAR(q.min_volume, 1.0, 1e-14);
  EXPECT_NEAR(q.max_volume, 1.0, 1e-14);
  EXPECT_NEAR(q.total_volume, 27.0, 1e-12);
  EXPECT_NEAR(q.min_scaled_jacobian, 1.0, 1e-15);
  EXPECT_NEAR(q.max_non_orthogonality, 0.0, 1e-9);
  EXPECT_NEAR(q.max_skewness, 0.0, 1e-12);
  EXPECT_NEAR(q.max_aspect_ratio, 1.0, 1e-12);
  EXPECT_NEAR(q.max_growth_ratio, 1.0, 1e-12);
  EXPECT_EQ(q.n_invalid_cells, 0);
  ASSERT_EQ(q.faces_per_patch.size(), 6u);
  EXPECT_EQ(q.faces_per_patch[0].first, "xmin");
  EXPECT_EQ(q.faces_per_patch[0].second, 9);
  EXPECT_NO_THROW(check_cells(m, q));
}

TEST(MeshQuality, NonOrthogonalityOfABoxShearedByPhiIsPhi) {
  // x' = x + y tan φ: cells are parallelepipeds; both the j-faces (normal ŷ, centroids
  // offset along (tan φ, 1, 0)) and the i-faces (normal ∝ (1, −tan φ, 0), centroids offset
  // along x̂) are φ off orthogonal. Scaled Jacobian cos φ.
  const double phi_deg = 25.0, phi = phi_deg * std::numbers::pi / 180.0;
  const auto m = box_mesh(4, 4, 2, [&](int i, int j, int k) {
    return std::array<double, 3>{i + std::tan(phi) * j, double(j), double(k)};
  });
  const MeshQuality q = compute_quality(m);
  EXPECT_NEAR(q.max_non_orthogonality, phi_deg, 1e-9);
  EXPECT_NEAR(q.min_scaled_jacobian, std::cos(phi), 1e-14);
  EXPECT_NEAR(q.min_volume, 1.0, 1e-14);
}

TEST(MeshQuality, GrowthRatioOfAGeometricallyStretchedBoxIsTheStretchRatio) {
  const double r = 1.15;
  const auto m = box_mesh(8, 2, 2, [&](int i, int j, int k) {
    return std::array<double, 3>{(std::pow(r, i) - 1.0) / (r - 1.0), double(j), double(k)};
  });
  const MeshQuality q = compute_quality(m);
  EXPECT_NEAR(q.max_growth_ratio, r, 1e-12);
  EXPECT_NEAR(q.max_non_orthogonality, 0.0, 1e-9);
}

TEST(MeshQuality, AspectRatioOfFourByOneByOneCellsIsFour) {
  // checkMesh: max(A_max/A_min, Σ|S|/(6 V^⅔)) = max(8/2, 18/(6·4^⅔)) = 4.
  const auto m = box_mesh(3, 2, 2, [](int i, int j, int k) {
    return std::array<double, 3>{4.0 * i, double(j), double(k)};
  });
  EXPECT_NEAR(compute_quality(m).max_aspect_ratio, 4.0, 1e-12);
}

TEST(MeshQuality, SkewnessOfAFaceWhoseCentreIsOffTheCentroidLine) {
  // Two unit cubes side by side in x; move the shared face's nodes up by s in z: the
  // face centre is (1, ½, ½ + s), the centroid line crosses the face plane at (1, ½, ½ + s/2)
  // (each centroid moves by s/2), so |sv| = s/2; the face's extent along ẑ from its centre
  // is ½, and 0.2|d| = 0.2 < ½: skewness = (s/2)/½ = s. The end faces x = 0, 2 (boundary
  // formula: the normal through the owner centroid) are off by s/2 too; the tilted faces
  // z = 0, 1 by ½ sin(atan s) < s/2.
  auto m = box_mesh(2, 1, 1);
  const double s = 0.1;
  for (index_t n = 0; n < m.n_nodes(); ++n)
    if (m.x[n] == 1.0) m.z[n] += s;
  const MeshQuality q = compute_quality(m);
  EXPECT_NEAR(q.max_skewness, s, 1e-12);
}

TEST(MeshQuality, AnInvertedCellIsRejectedWithItsIndexAndLabel) {
  auto m = box_mesh(3, 3, 3);
  const index_t bad = 13;  // the centre cell, (1, 1, 1)
  index_t* nodes = m.cell_nodes.data() + m.cell_offsets[bad];
  std::swap_ranges(nodes, nodes + 4, nodes + 4);  // top and bottom exchanged: inside out
  const MeshQuality q = compute_quality(m);
  EXPECT_EQ(q.n_invalid_cells, 1);
  ASSERT_EQ(q.invalid_cells.size(), 1u);
  EXPECT_EQ(q.invalid_cells[0], bad);
  EXPECT_NEAR(q.min_volume, -1.0, 1e-14);
  EXPECT_EQ(q.min_volume_cell, bad);
  EXPECT_LT(q.min_scaled_jacobian, 0.0);
  EXPECT_THROW(check_cells(m, q), CheckError);
  try {
    check_cells(m, q, [](index_t c) {
      return "block core, i=" + std::to_string(c % 3) + " j=" + std::to_string(c / 3 % 3) +
             " k=" + std::to_string(c / 9);
    });
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cell 13 (block core, i=1 j=1 k=1): volume -1"), std::string::npos)
        << what;
  }
}

TEST(MeshQuality, CellValidityCheckWithoutAFaceListNamesTheInvertedCells) {
  auto m = box_mesh(4, 4, 4);
  EXPECT_NO_THROW(check_cell_validity(m));
  for (index_t bad : {21, 42}) {
    index_t* nodes = m.cell_nodes.data() + m.cell_offsets[bad];
    std::swap_ranges(nodes, nodes + 4, nodes + 4);
  }
  try {
    check_cell_validity(m, [](index_t c) { return "label " + std::to_string(c); });
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mesh has 2 invalid cells"), std::string::npos) << what;
    EXPECT_NE(what.find("cell 21 (label 21)"), std::string::npos) << what;
    EXPECT_NE(what.find("cell 42 (label 42)"), std::string::npos) << what;
  }
}

TEST(MeshQuality, ACollapsedHexIsRejected) {
  auto m = box_mesh(2, 1, 1);
  // Move node (1,1,1) onto node (1,0,1): cell 0 and cell 1 both get a zero-length edge.
  m.x[10] = m.x[7];
  m.y[10] = m.y[7];
  m.z[10] = m.z[7];
  const MeshQuality q = compute_quality(m);
  EXPECT_EQ(q.n_invalid_cells, 2);
  EXPECT_THROW(check_cells(m, q), CheckError);
}

TEST(MeshQuality, JsonHasEveryQuantityAndThePatchCounts) {
  const auto m = test::ring_mesh(8, 2, 3);
  const MeshQuality q = compute_quality(m);
  const auto j = nlohmann::json::parse(quality_json(q));
  EXPECT_EQ(j.at("n_cells").get<int>(), m.n_cells());
  EXPECT_EQ(j.at("n_penta").get<int>(), 8 * 3);
  EXPECT_EQ(j.at("n_hexa").get<int>(), 8 * 3);
  for (const char* key : {"min_volume", "max_volume", "min_scaled_jacobian",
                          "max_non_orthogonality_deg", "max_skewness", "max_aspect_ratio",
                          "max_growth_ratio", "n_invalid_cells"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j.at("min_scaled_jacobian").get<double>(), q.min_scaled_jacobian);
  EXPECT_EQ(j.at("faces_per_patch").at("body").get<int>(), 8 * 3);
  EXPECT_EQ(j.at("faces_per_patch").at("farfield").get<int>(), 8 * 2);
  std::ostringstream os;
  print_quality(os, q);
  EXPECT_NE(os.str().find("48 (24 hexa, 24 penta)"), std::string::npos) << os.str();
}

}  // namespace
}  // namespace dynstab::mesh
