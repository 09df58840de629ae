// The CH-topology mesh of the Basic Finner against conservation laws and the geometry stage:
// closed cells, divergence theorem, domain volume and wall areas (B-rep, geometry stage)
// converging with level, nodes on the geometry, "x" = rotated "+", other fin counts,
// nested levels, rejected parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "dynstab/case_file.hpp"
#include "dynstab/geometry.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_quality.hpp"
#include "dynstab/mesher.hpp"
#include "geometry_fixture.hpp"

namespace dynstab::mesher {
namespace {

using geometry::GeometryConfig;
using geometry::GeometryReport;
using mesh::index_t;
using mesh::UnstructuredMesh;
constexpr double pi = std::numbers::pi;

using test::basic_finner_report;

double component_area(const GeometryReport& r, const std::string& name) {
  for (const auto& [n, a] : r.component_area)
    if (n == name) return a;
  ADD_FAILURE() << "geometry report has no component " << name;
  return 0.0;
}

MeshBuild mesh_at(int level, GeometryConfig g = {}) {
  MeshConfig c;
  c.level = level;
  return build_mesh(g, c);
}

const MeshBuild& plus_level0() {
  static const MeshBuild b = mesh_at(0);
  return b;
}

double total_volume(const UnstructuredMesh& m) {
  double v = 0.0;
  for (index_t c = 0; c < m.n_cells(); ++c) v += mesh::cell_metrics(m, c).volume;
  return v;
}

double patch_area(const UnstructuredMesh& m, const std::string& family) {
  for (const auto& [name, a] : patch_areas(m))
    if (name == family) return a;
  ADD_FAILURE() << "mesh has no patch " << family;
  return 0.0;
}

TEST(Mesher, LevelZeroIsATestSizedMeshOfHexesAndAxisPrisms) {
  const MeshBuild& b = plus_level0();
  EXPECT_GE(b.mesh.n_cells(), 20000);
  EXPECT_LE(b.mesh.n_cells(), 50000);
  int prisms = 0;
  for (index_t c = 0; c < b.mesh.n_cells(); ++c) {
    const int n = b.mesh.cell_size(c);
    ASSERT_TRUE(n == 8 || n == 6);
    if (n == 6) {
      ++prisms;
      // a prism has an edge on the axis: two of its nodes at r = 0
      int on_axis = 0;
      for (index_t k = b.mesh.cell_offsets[static_cast<std::size_t>(c)]; k < b.mesh.cell_offsets[static_cast<std::size_t>(c) + 1]; ++k) {
        const auto v = static_cast<std::size_t>(b.mesh.cell_nodes[static_cast<std::size_t>(k)]);
        if (b.mesh.y[v] == 0.0 && b.mesh.z[v] == 0.0) ++on_axis;
      }
      EXPECT_EQ(on_axis, 2);
    }
  }
  // prisms: the axis upstream of the tip (nose block i = 0) and behind the base (core j = 0)
  const int expected = b.n_azimuthal * (b.blocks[0].nj + b.blocks[3].ni);
  EXPECT_EQ(prisms, expected);
}

TEST(Mesher, EveryCellIsClosedWithPositiveVolumeAndJacobian) {
  const UnstructuredMesh& m = plus_level0().mesh;
  double worst = 0.0;
  for (index_t c = 0; c < m.n_cells(); ++c) {
    const mesh::CellMetrics cm = mesh::cell_metrics(m, c);
    ASSERT_GT(cm.volume, 0.0) << plus_level0().label(c);
    worst = std::max(worst, cm.closure.norm() / cm.area_sum);
  }
  EXPECT_LT(worst, 1e-12);
  const mesh::MeshQuality q = mesh::compute_quality(m);
  EXPECT_EQ(q.n_invalid_cells, 0);
  EXPECT_GT(q.min_scaled_jacobian, 0.0);
  EXPECT_NO_THROW(mesh::check_cells(m, q));
}

TEST(Mesher, NoCellIsInvertedAtTheFinerLevels) {
  // Level 3 (2.7 M cells) is checked by the mesh study (docs/mesh.md); here levels 1 and 2.
  for (int level : {1, 2}) {
    const MeshBuild b = mesh_at(level);
    EXPECT_NO_THROW(mesh::check_cell_validity(b.mesh, [&b](index_t c) { return b.label(c); })) << "level " << level;
  }
}

TEST(Mesher, CellVolumesSumToTheVolumeTheBoundaryEncloses) {
  const UnstructuredMesh& m = plus_level0().mesh;
  const double v = total_volume(m);
  EXPECT_NEAR(mesh::boundary_enclosed_volume(m), v, 1e-10 * v);
}

TEST(Mesher, FluidVolumeApproachesDomainMinusBodyWithLevel) {
  const GeometryReport& g = basic_finner_report();
  const double exact = domain_volume(MeshConfig{}) - g.volume;
  // hemisphere of 45 D + cylinder of 45 D x 90 D, independently:
  EXPECT_NEAR(domain_volume(MeshConfig{}), 2.0 / 3.0 * pi * std::pow(45.0, 3) + pi * 45.0 * 45.0 * 90.0,
              1e-9);
  const double e0 = std::abs(total_volume(plus_level0().mesh) - exact) / exact;
  const double e1 = std::abs(total_volume(mesh_at(1).mesh) - exact) / exact;
  EXPECT_LT(e0, 5e-3);
  EXPECT_LT(e1, e0);
  RecordProperty("volume_error_level0", std::to_string(e0));
  RecordProperty("volume_error_level1", std::to_string(e1));
}

TEST(Mesher, WallPatchAreasApproachTheGeometryComponentAreasWithLevel) {
  const GeometryReport& g = basic_finner_report();
  const MeshBuild b1 = mesh_at(1);
  for (const std::string name : {"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"}) {
    const double ref = component_area(g, name);
    const double e0 = std::abs(patch_area(plus_level0().mesh, name) - ref) / ref;
    const double e1 = std::abs(patch_area(b1.mesh, name) - ref) / ref;
    EXPECT_LT(e0, 5e-3) << name;
    EXPECT_LT(e1, e0) << name;
  }
}

// Fin k's frame: ζ radial along (0, sin φ, cos φ), η along (0, cos φ, −sin φ).
std::pair<double, double> fin_frame(double y, double z, double phi) {
  return {y * std::sin(phi) + z * std::cos(phi), y * std::cos(phi) - z * std::sin(phi)};
}

TEST(Mesher, WallNodesLieOnTheGeometryAndNoNodeIsInsideTheBody) {
  const GeometryConfig gc;
  const geometry::Shape shape(gc);
  const UnstructuredMesh& m = plus_level0().mesh;
  const double tol = 1e-12;
  for (const mesh::Patch& p : m.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (index_t v : p.face_nodes) {
      const auto i = static_cast<std::size_t>(v);
      const double x = m.x[i], r = std::hypot(m.y[i], m.z[i]);
      if (p.family == "nose") {
        EXPECT_NEAR(r, shape.body_radius_at(x), tol) << "x = " << x;
        EXPECT_LE(x, shape.nose_length() + tol);
      } else if (p.family == "body") {
        EXPECT_NEAR(r, 0.5, tol);
        EXPECT_GE(x, shape.nose_length() - tol);
      } else if (p.family == "base") {
        EXPECT_NEAR(x, gc.length, tol);
        EXPECT_LE(r, 0.5 + tol);
      } else {  // fin k: wedge face, leading-edge circle, tip plane, trailing-edge plane or root
        const int k = std::stoi(p.family.substr(3));
        const auto [zeta, eta] = fin_frame(m.y[i], m.z[i], gc.fin_roll_angle(k));
        const double dle = std::hypot(x - shape.fin_le_center_x(), eta) - gc.fin_le_radius;
        const bool wedge = std::abs(std::abs(eta) - shape.fin_half_thickness(x)) < tol && x >= shape.fin_le_tangent_x() - tol;
        const bool le = std::abs(dle) < tol && x <= shape.fin_le_tangent_x() + tol;
        const bool tip = std::abs(zeta - gc.fin_tip_radius()) < tol;
        const bool te = std::abs(x - gc.fin_te_x()) < tol;
        EXPECT_TRUE(wedge || le || tip || te) << p.family << " node (" << x << ", " << m.y[i] << ", " << m.z[i] << ")";
        EXPECT_LE(std::abs(eta), shape.fin_section_half_thickness(x) + tol);
        EXPECT_LE(zeta, gc.fin_tip_radius() + tol);
      }
    }
  }
  // No node strictly inside the body of revolution or a fin.
  for (index_t v = 0; v < m.n_nodes(); ++v) {
    const auto i = static_cast<std::size_t>(v);
    const double x = m.x[i], r = std::hypot(m.y[i], m.z[i]);
    if (x > shape.nose_tip_x() && x < gc.length) {
      ASSERT_GE(r, shape.body_radius_at(x) - tol) << x;
    }
    for (int k = 1; k <= gc.fin_count; ++k) {
      const auto [zeta, eta] = fin_frame(m.y[i], m.z[i], gc.fin_roll_angle(k));
      const bool inside = x > gc.fin_le_x() && x < gc.fin_te_x() && zeta > 0 && zeta < gc.fin_tip_radius() - tol &&
                          std::abs(eta) < shape.fin_section_half_thickness(x) - tol && r > 0.5;
      ASSERT_FALSE(inside) << "node (" << x << ", " << m.y[i] << ", " << m.z[i] << ") inside fin " << k;
    }
  }
}

TEST(Mesher, TheCrossFinSetIsThePlusSetRotatedByHalfAFinSpacing) {
  GeometryConfig gx;
  gx.fin_set = geometry::FinSet::cross;
  const MeshBuild x = mesh_at(0, gx);
  const UnstructuredMesh& mp = plus_level0().mesh;
  const UnstructuredMesh& mx = x.mesh;
  ASSERT_EQ(mx.n_nodes(), mp.n_nodes());
  ASSERT_EQ(mx.cell_nodes, mp.cell_nodes);
  const double a = pi / 4;  // 180°/n for n = 4: roll right-handed about −x turns +z towards +y
  double worst = 0.0;
  for (std::size_t i = 0; i < mp.x.size(); ++i) {
    const double y = mp.y[i] * std::cos(a) + mp.z[i] * std::sin(a);
    const double z = -mp.y[i] * std::sin(a) + mp.z[i] * std::cos(a);
    worst = std::max({worst, std::abs(mx.x[i] - mp.x[i]), std::abs(mx.y[i] - y), std::abs(mx.z[i] - z)});
  }
  EXPECT_LT(worst, 1e-12 * 45.0);
  ASSERT_EQ(mx.patches.size(), mp.patches.size());
  for (std::size_t p = 0; p < mp.patches.size(); ++p) {
    EXPECT_EQ(mx.patches[p].family, mp.patches[p].family);
    EXPECT_EQ(mx.patches[p].face_nodes, mp.patches[p].face_nodes);
  }
}

TEST(Mesher, OtherFinCountsAndABodyOfRevolutionGiveValidMeshes) {
  const double fin_area_4 = patch_area(plus_level0().mesh, "fin1");
  for (int n : {0, 3, 6, 8}) {
    GeometryConfig g;
    g.fin_count = n;
    const MeshBuild b = mesh_at(0, g);
    const UnstructuredMesh& m = b.mesh;
    EXPECT_NO_THROW(mesh::check_cell_validity(m, [&b](index_t c) { return b.label(c); })) << n << " fins";
    const double v = total_volume(m);
    EXPECT_NEAR(mesh::boundary_enclosed_volume(m), v, 1e-10 * v) << n << " fins";
    EXPECT_EQ(m.patches.size(), static_cast<std::size_t>(5 + n));
    EXPECT_EQ(b.n_azimuthal % std::max(n, 1), 0);
    for (int k = 1; k <= n; ++k)  // each fin is meshed alike, whatever the fin count
      EXPECT_NEAR(patch_area(m, mesh::family_fin(k)), fin_area_4, 1e-9 * fin_area_4) << n << " fins, fin " << k;
    if (n == 0) {  // cylinder 0.5 D x (10 − 2.836) D and base disk, inscribed polygons
      const geometry::Shape s(g);
      const double cyl = pi * (g.length - s.nose_length()), disk = pi * 0.25;
      EXPECT_NEAR(patch_area(m, "body"), cyl, 5e-3 * cyl);
      EXPECT_NEAR(patch_area(m, "base"), disk, 5e-3 * disk);
    }
  }
}

TEST(Mesher, LevelsRefineEveryEdgeAndContainTheCoarserNodes) {
  const MeshBuild& b0 = plus_level0();
  const MeshBuild b1 = mesh_at(1);
  EXPECT_EQ(b1.mesh.n_cells(), 8 * b0.mesh.n_cells());  // (L + 1)³
  EXPECT_EQ(b1.n_azimuthal, 2 * b0.n_azimuthal);
  for (std::size_t k = 0; k < b0.blocks.size(); ++k) {
    EXPECT_EQ(b1.blocks[k].ni, 2 * b0.blocks[k].ni);
    EXPECT_EQ(b1.blocks[k].nj, 2 * b0.blocks[k].nj);
  }
  std::set<std::tuple<long long, long long, long long>> fine;
  auto key = [](double x, double y, double z) {
    return std::tuple{std::llround(x * 1e9), std::llround(y * 1e9), std::llround(z * 1e9)};
  };
  for (std::size_t i = 0; i < b1.mesh.x.size(); ++i) fine.insert(key(b1.mesh.x[i], b1.mesh.y[i], b1.mesh.z[i]));
  std::size_t missing = 0;
  for (std::size_t i = 0; i < b0.mesh.x.size(); ++i)
    missing += fine.count(key(b0.mesh.x[i], b0.mesh.y[i], b0.mesh.z[i])) == 0;
  EXPECT_EQ(missing, 0u);
}

TEST(Mesher, LinesGrowByAtMostMaxGrowthFromTheDesignLevelOn) {
  const MeshConfig c;
  EXPECT_GT(plus_level0().max_line_growth, c.max_growth);  // level 0 is the coarse test mesh
  const MeshBuild b2 = mesh_at(design_level);
  EXPECT_LE(b2.max_line_growth, c.max_growth * (1 + 1e-9));
}

// mesh.wake_max_spacing: the wake keeps its stations from the base until its cells reach the
// cap and is uniform from there to the outlet (the cap is at the design level; level L's
// cells are (design_level + 1)/(L + 1) times longer); nothing ahead of that moves and the
// outlet stays where it was.
TEST(Mesher, TheWakeCapBoundsTheWakeCellsAndLeavesTheMeshAheadOfTheBaseAlone) {
  const MeshBuild& free = plus_level0();
  MeshConfig c;
  c.level = 0;
  c.wake_max_spacing = 1.0;
  const MeshBuild capped = build_mesh(GeometryConfig{}, c);
  const double x_base = GeometryConfig{}.length;
  auto axis_stations_behind_base = [&](const MeshBuild& b) {
    std::set<long long> keys;
    for (std::size_t i = 0; i < b.mesh.x.size(); ++i)
      if (b.mesh.y[i] == 0.0 && b.mesh.z[i] == 0.0 && b.mesh.x[i] >= x_base - 1e-9) keys.insert(std::llround(b.mesh.x[i] * 1e9));
    std::vector<double> xs;
    for (long long k : keys) xs.push_back(static_cast<double>(k) * 1e-9);
    return xs;
  };
  const std::vector<double> xf = axis_stations_behind_base(free), xc = axis_stations_behind_base(capped);
  ASSERT_GE(xf.size(), 3u);
  ASSERT_GT(xc.size(), xf.size());
  EXPECT_NEAR(xc.front(), x_base, 1e-9);
  EXPECT_NEAR(xc.back(), xf.back(), 1e-9);  // the outlet
  auto largest_step = [](const std::vector<double>& xs) {
    double big = 0.0;
    for (std::size_t i = 1; i < xs.size(); ++i) big = std::max(big, xs[i] - xs[i - 1]);
    return big;
  };
  const double scale = double(design_level + 1) / double(c.level + 1);
  EXPECT_LE(largest_step(xc), scale * c.wake_max_spacing * (1 + 1e-9));
  EXPECT_GT(largest_step(xf), 2.0 * scale * c.wake_max_spacing);  // the cap is active here
  // The near wake is the uncapped one, the rest uniform.
  std::size_t same = 0;
  while (same < xf.size() && std::abs(xc[same] - xf[same]) < 1e-9) ++same;
  ASSERT_GE(same, 3u);
  ASSERT_LT(same, xc.size() - 2);
  const double h = xc[same] - xc[same - 1];
  for (std::size_t i = same; i < xc.size(); ++i) EXPECT_NEAR(xc[i] - xc[i - 1], h, 1e-9 * h) << i;
  // Ahead of the base the nodes are the same.
  auto nodes_ahead = [&](const MeshBuild& b) {
    std::set<std::tuple<long long, long long, long long>> keys;
    for (std::size_t i = 0; i < b.mesh.x.size(); ++i)
      if (b.mesh.x[i] < x_base - 1e-9)
        keys.insert({std::llround(b.mesh.x[i] * 1e9), std::llround(b.mesh.y[i] * 1e9), std::llround(b.mesh.z[i] * 1e9)});
    return keys;
  };
  EXPECT_TRUE(nodes_ahead(capped) == nodes_ahead(free));
  // Off by default, and then absent from the canonical text (older mesh hashes hold).
  EXPECT_EQ(MeshConfig{}.wake_max_spacing, 0.0);
  EXPECT_EQ(MeshConfig{}.canonical().find("wake_max_spacing"), std::string::npos);
  EXPECT_NE(c.canonical().find("wake_max_spacing=1"), std::string::npos);
}

TEST(Mesher, AnInvalidCellIsReportedWithItsBlockAndIndex) {
  MeshBuild b = mesh_at(0);
  // Invert cell 100 by swapping its two quads (bottom and top faces).
  const auto o = static_cast<std::size_t>(b.mesh.cell_offsets[100]);
  ASSERT_EQ(b.mesh.cell_size(100), 8);
  for (int v = 0; v < 4; ++v) std::swap(b.mesh.cell_nodes[o + v], b.mesh.cell_nodes[o + 4 + v]);
  const mesh::MeshQuality q = mesh::compute_quality(b.mesh);
  try {
    mesh::check_cells(b.mesh, q, [&b](index_t c) { return b.label(c); });
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find(b.label(100)), std::string::npos) << e.what();
  }
}

std::string rejection(const std::string& toml) {
  try {
    const CaseFile f = CaseFile::parse(toml, "case.toml");
    const GeometryConfig g = GeometryConfig::from_section(f.section("geometry"));
    MeshConfig c = MeshConfig::from_section(f.section("mesh"));
    c.validate(f.file(), g);
    build_mesh(g, c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Mesher, ParametersThatCannotMakeAMeshAreRejectedByName) {
  const std::pair<const char*, const char*> cases[] = {
      {"[mesh]\nfarfield_radius = 1.0\n", "mesh.farfield_radius"},
      {"[mesh]\ndownstream_length = 5.0\n", "mesh.downstream_length"},
      {"[mesh]\nwall_spacing = 2.0\n", "mesh.wall_spacing"},
      {"[mesh]\nfin_surface_spacing = 0.5\n", "mesh.fin_surface_spacing"},
      {"[mesh]\nnose_tip_spacing = 5.0\n", "mesh.nose_tip_spacing"},
      {"[mesh]\nlevel = 9\n", "mesh.level"},
      {"[mesh]\nmax_growth = 1.0\n", "mesh.max_growth"},
      {"[mesh]\nwake_max_spacing = 0.01\n", "mesh.wake_max_spacing"},
      {"[mesh]\nspacing = 0.1\n", "mesh.spacing"},
      {"[geometry]\nfin_le_radius = 0.0\n", "geometry.fin_le_radius"},
  };
  for (const auto& [toml, key] : cases) {
    const std::string msg = rejection(toml);
    EXPECT_NE(msg.find(key), std::string::npos) << toml << " gave: " << msg;
  }
  EXPECT_EQ(rejection("[mesh]\nlevel = 0\n"), "");
}

TEST(Mesher, ThePolyMeshFormatIsAsciiOrBinaryAndOnlyWithPolyMesh) {
  const auto mesh_table = [](const std::string& toml) {
    return MeshConfig::from_section(CaseFile::parse(toml, "case.toml").section("mesh"));
  };
  EXPECT_EQ(MeshConfig{}.polymesh_format, mesh::FoamFormat::ascii);
  const MeshConfig binary = mesh_table("[mesh]\npolymesh = true\npolymesh_format = \"binary\"\n");
  EXPECT_EQ(binary.polymesh_format, mesh::FoamFormat::binary);
  EXPECT_NE(binary.canonical().find("polymesh_format=binary\n"), std::string::npos);
  // ASCII, the default, leaves the canonical text (and so every existing mesh hash) as it was.
  const MeshConfig ascii = mesh_table("[mesh]\npolymesh = true\npolymesh_format = \"ascii\"\n");
  EXPECT_EQ(ascii.canonical(), mesh_table("[mesh]\npolymesh = true\n").canonical());
  EXPECT_EQ(ascii.canonical().find("polymesh_format"), std::string::npos);
  for (const char* toml : {"[mesh]\npolymesh = true\npolymesh_format = \"BINARY\"\n",
                           "[mesh]\npolymesh = true\npolymesh_format = 1\n",
                           "[mesh]\npolymesh_format = \"binary\"\n",
                           "[mesh]\npolymesh = false\npolymesh_format = \"ascii\"\n"}) {
    const std::string msg = rejection(toml);
    EXPECT_NE(msg.find("case.toml: mesh.polymesh_format"), std::string::npos) << toml << " gave: " << msg;
  }
  EXPECT_NE(rejection("[mesh]\npolymesh = true\npolymesh_format = \"hdf5\"\n").find("\"ascii\", \"binary\""),
            std::string::npos);
}

}  // namespace
}  // namespace dynstab::mesher
