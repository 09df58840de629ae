// build_geometry against independent formulas: volumes and areas per component (B-rep and
// triangulation), fin positions from the written STL, the "x" set as the "+" set rotated
// by 45°, the written files, and nothing written for bad input.
#include <gtest/gtest.h>
#include <gmsh.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "dynstab/atomic_file.hpp"
#include "dynstab/geometry.hpp"
#include "formulas.hpp"

namespace dynstab::geometry {
namespace {

namespace fs = std::filesystem;
using test::BodyFormulas;
using test::FinFormulas;
const double pi = std::numbers::pi;

// A fresh folder per test (ctest runs tests in parallel processes).
class GeometryBuild : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dynstab_geometry_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

double area_of(const GeometryReport& r, const std::string& name) {
  for (const auto& [n, a] : r.component_area)
    if (n == name) return a;
  ADD_FAILURE() << "no component " << name;
  return 0;
}
double stl_area_of(const GeometryReport& r, const std::string& name) {
  for (const auto& [n, a] : r.component_stl_area)
    if (n == name) return a;
  ADD_FAILURE() << "no component " << name;
  return 0;
}

struct Box {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
};

// Bounding box of one component's vertices, optionally rolled by -angle about x (so that
// a fin at roll angle `angle` is brought to the top, +z).
Box component_box(const TriangleSurface& s, const std::string& name, double angle = 0.0) {
  Box b;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.component_names[s.component[t]] != name) continue;
    for (std::size_t i : s.triangles[t]) {
      const auto& p = s.points[i];
      // Fin direction (0, sin φ, cos φ) → (0, 0, 1): rotate by −φ about −x.
      const std::array<double, 3> q{p[0], p[1] * std::cos(angle) - p[2] * std::sin(angle),
                                    p[1] * std::sin(angle) + p[2] * std::cos(angle)};
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], q[k]);
        b.hi[k] = std::max(b.hi[k], q[k]);
      }
    }
  }
  return b;
}

TEST_F(GeometryBuild, BodyOfRevolutionMatchesCapConeAndCylinder) {
  GeometryConfig c;
  c.fin_count = 0;
  const GeometryReport r = build_geometry(c, dir_);
  const BodyFormulas f(c);
  EXPECT_NEAR(r.volume / f.volume, 1.0, 1e-3);
  EXPECT_NEAR(r.stl_volume / f.volume, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "nose") / f.nose_area, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "body") / f.cylinder_area, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "base") / f.base_area, 1.0, 1e-3);
  for (const char* n : {"nose", "body", "base"}) {
    EXPECT_NEAR(stl_area_of(r, n) / area_of(r, n), 1.0, 1e-3) << n;
  }
  EXPECT_EQ(r.component_area.size(), 3u);
  // Volume: 6.39 D³ = π/4·7.164 + cone, about the Basic Finner body's.
  EXPECT_NEAR(f.volume, pi / 4 * (10 - 0.5 / std::tan(10 * pi / 180)) + pi / 12 * 0.5 / std::tan(10 * pi / 180), 1e-4);
}

TEST_F(GeometryBuild, BasicFinnerMatchesBodyPlusFourWedgeFins) {
  const GeometryConfig c;
  const GeometryReport r = build_geometry(c, dir_);
  const BodyFormulas b(c);
  const FinFormulas fin(c);
  EXPECT_NEAR(r.volume / (b.volume + 4 * fin.volume), 1.0, 1e-3);
  EXPECT_NEAR(r.stl_volume / (b.volume + 4 * fin.volume), 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "nose") / b.nose_area, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "body") / (b.cylinder_area - 4 * fin.footprint), 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "base") / b.base_area, 1.0, 1e-3);
  for (int k = 1; k <= 4; ++k) {
    const std::string n = "fin" + std::to_string(k);
    EXPECT_NEAR(area_of(r, n) / fin.area, 1.0, 1e-3) << n;
    EXPECT_NEAR(stl_area_of(r, n) / fin.area, 1.0, 1e-3) << n;
  }
  for (const char* n : {"nose", "body", "base"}) {
    EXPECT_NEAR(stl_area_of(r, n) / area_of(r, n), 1.0, 1e-3) << n;
  }
  // A fin is ~2.13 D² (two 1 D² wedge faces, tip, trailing edge, leading edge) and 0.06 D³.
  EXPECT_NEAR(fin.area, 2 * 1.0 + 0.044 + 0.08 + 0.0126, 0.01);
  EXPECT_NEAR(fin.volume, 0.044 * 1.0, 0.002);
  EXPECT_NEAR(r.reference_area, pi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(r.reference_length, 1.0);
}

TEST_F(GeometryBuild, StlPutsFinLeadingEdgesAtNineAndTheNoseJunctionAtHalfOverTanTen) {
  const GeometryConfig c;
  build_geometry(c, dir_);
  const TriangleSurface s = read_stl(dir_ / stl_file);
  ASSERT_EQ(s.component_names, (std::vector<std::string>{"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"}));
  for (int k = 1; k <= 4; ++k) {
    const Box b = component_box(s, "fin" + std::to_string(k), c.fin_roll_angle(k));
    EXPECT_NEAR(b.lo[0], 9.0, 1e-9) << "fin" << k;   // leading edge
    EXPECT_NEAR(b.hi[0], 10.0, 1e-9) << "fin" << k;  // trailing edge at the base
    EXPECT_NEAR(b.hi[2], 1.5, 1e-9) << "fin" << k;   // tip at R + span
    EXPECT_NEAR(b.hi[1], 0.04, 1e-9) << "fin" << k;  // trailing-edge half-thickness
    EXPECT_NEAR(b.lo[1], -0.04, 1e-9) << "fin" << k;
    EXPECT_NEAR(b.lo[2], std::sqrt(0.25 - 0.04 * 0.04), 1e-9) << "fin" << k;  // root corner on the cylinder
  }
  const Box nose = component_box(s, "nose");
  EXPECT_NEAR(nose.hi[0], 0.5 / std::tan(10 * pi / 180), 1e-3);
  EXPECT_NEAR(nose.hi[0], BodyFormulas(c).nose_length, 1e-9);
  EXPECT_NEAR(nose.lo[0], BodyFormulas(c).x_tip, 1e-9);
  const Box body = component_box(s, "body");
  EXPECT_NEAR(body.lo[0], BodyFormulas(c).nose_length, 1e-9);
  EXPECT_NEAR(body.hi[0], 10.0, 1e-9);
  EXPECT_NEAR(body.hi[2], 0.5, 1e-9);
  const Box base = component_box(s, "base");
  EXPECT_NEAR(base.lo[0], 10.0, 1e-12);
  EXPECT_NEAR(base.hi[0], 10.0, 1e-12);
}

TEST_F(GeometryBuild, CgalChecksPassOnTheWrittenStlAndCatchBrokenCopies) {
  const GeometryReport r = build_geometry(GeometryConfig{}, dir_);
  const TriangleSurface s = read_stl(dir_ / stl_file);
  const SurfaceMeasures m = check_surface(s, "surface.stl");
  EXPECT_NEAR(m.volume, r.stl_volume, 1e-12);
  EXPECT_NEAR(m.volume / r.volume, 1.0, 1e-3);
  EXPECT_EQ(s.triangles.size(), r.n_triangles);

  // A triangle of fin2 away from its edges (all three neighbours in fin2) removed: a hole.
  const std::size_t fin2 = 4;
  std::vector<int> uses_other(s.points.size(), 0);
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    if (s.component[t] != fin2)
      for (std::size_t i : s.triangles[t]) uses_other[i] = 1;
  std::size_t victim = 0;
  while (s.component[victim] != fin2 || uses_other[s.triangles[victim][0]] || uses_other[s.triangles[victim][1]] ||
         uses_other[s.triangles[victim][2]])
    ++victim;
  TriangleSurface holed = s;
  holed.triangles.erase(holed.triangles.begin() + static_cast<long>(victim));
  holed.component.erase(holed.component.begin() + static_cast<long>(victim));
  try {
    check_surface(holed, "surface.stl");
    ADD_FAILURE() << "a hole passed the check";
  } catch (const CheckError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("surface.stl: surface check 'closed' failed at (", 0), 0u) << msg;
    EXPECT_NE(msg.find(") in fin2: an edge with one triangle"), std::string::npos) << msg;
  }

  // Every normal reversed: inward orientation.
  TriangleSurface inward = s;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  try {
    check_surface(inward, "surface.stl");
    ADD_FAILURE() << "inward normals passed the check";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("surface check 'outward orientation' failed at (10, "), std::string::npos)
        << e.what();
  }

  // One vertex on top of the cylinder pushed through the body: self-intersection.
  TriangleSurface dented = s;
  std::size_t top = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (std::abs(s.points[i][0] - 6.0) + std::abs(s.points[i][2] - 0.5) <
        std::abs(s.points[top][0] - 6.0) + std::abs(s.points[top][2] - 0.5))
      top = i;
  ASSERT_NEAR(s.points[top][2], 0.5, 1e-9);
  dented.points[top][2] = -0.7;
  try {
    check_surface(dented, "surface.stl");
    ADD_FAILURE() << "a self-intersection passed the check";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("surface check 'no self-intersection' failed at ("), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(") in body: "), std::string::npos) << e.what();
  }
}

TEST_F(GeometryBuild, CrossSetIsThePlusSetRotatedByFortyFiveDegrees) {
  GeometryConfig plus, cross;
  cross.fin_set = FinSet::cross;
  const GeometryReport rp = build_geometry(plus, dir_ / "plus");
  const GeometryReport rx = build_geometry(cross, dir_ / "cross");
  EXPECT_NEAR(rx.volume / rp.volume, 1.0, 1e-9);
  ASSERT_EQ(rx.component_area.size(), rp.component_area.size());
  for (std::size_t i = 0; i < rp.component_area.size(); ++i)
    EXPECT_NEAR(rx.component_area[i].second / rp.component_area[i].second, 1.0, 1e-9) << rp.component_area[i].first;
  EXPECT_NEAR(rx.wetted_area / rp.wetted_area, 1.0, 1e-9);
  EXPECT_NEAR(cross.fin_roll_angle(1), pi / 4, 1e-15);
  // fin1 of the "x" set rolled back by 45° has the bounding box of fin1 of the "+" set.
  const Box bp = component_box(read_stl(dir_ / "plus" / stl_file), "fin1");
  const Box bx = component_box(read_stl(dir_ / "cross" / stl_file), "fin1", pi / 4);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(bx.lo[k], bp.lo[k], 1e-9) << k;
    EXPECT_NEAR(bx.hi[k], bp.hi[k], 1e-9) << k;
  }
  // ... and its own box is the rotated one: centred on the 45° diagonal (y = z).
  const Box bx_raw = component_box(read_stl(dir_ / "cross" / stl_file), "fin1");
  EXPECT_NEAR(bx_raw.hi[1], bx_raw.hi[2], 1e-9);
  EXPECT_NEAR(bx_raw.hi[1], 1.5 * std::cos(pi / 4) + 0.04 * std::sin(pi / 4), 1e-9);
}

TEST_F(GeometryBuild, OtherParametersMatchTheFormulasToo) {
  // Three fins, sharp tip, sharp leading edge, trailing edge ahead of the base, longer body.
  GeometryConfig c;
  c.length = 12;
  c.nose_half_angle_deg = 15;
  c.nose_tip_radius = 0;
  c.fin_count = 3;
  c.fin_chord = 1.5;
  c.fin_span = 0.7;
  c.fin_le_radius = 0;
  c.fin_te_thickness = 0.1;
  c.fin_te_station = 11.0;
  c.cg_x = 6.6;
  const GeometryReport r = build_geometry(c, dir_);
  const BodyFormulas b(c);
  const FinFormulas fin(c);
  EXPECT_NEAR(r.volume / (b.volume + 3 * fin.volume), 1.0, 1e-3);
  EXPECT_NEAR(r.stl_volume / r.volume, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "nose") / b.nose_area, 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "body") / (b.cylinder_area - 3 * fin.footprint), 1.0, 1e-3);
  EXPECT_NEAR(area_of(r, "base") / b.base_area, 1.0, 1e-3);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(area_of(r, "fin" + std::to_string(k)) / fin.area, 1.0, 1e-3);
  const TriangleSurface s = read_stl(dir_ / stl_file);
  for (int k = 1; k <= 3; ++k) {
    const Box bx = component_box(s, "fin" + std::to_string(k), c.fin_roll_angle(k));
    EXPECT_NEAR(bx.lo[0], 9.5, 1e-9);
    EXPECT_NEAR(bx.hi[0], 11.0, 1e-9);
    EXPECT_NEAR(bx.hi[2], 1.2, 1e-9);
  }
}

TEST_F(GeometryBuild, WritesStepStlAndJsonThatReadBack) {
  GeometryConfig c;
  c.cg_x = 6.1;
  c.diameter_m = 0.06;
  const GeometryReport r = build_geometry(c, dir_);
  for (const char* f : {step_file, stl_file, json_file}) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary file left behind
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();

  // geometry.json: parameters read back, values in D and SI.
  EXPECT_EQ(read_geometry_json(dir_ / json_file).canonical(), c.canonical());
  const nlohmann::json j = nlohmann::json::parse(read_file(dir_ / json_file));
  EXPECT_DOUBLE_EQ(j["volume"].get<double>(), r.volume);
  EXPECT_DOUBLE_EQ(j["reference"]["area"].get<double>(), pi / 4);
  EXPECT_DOUBLE_EQ(j["reference"]["length"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["reference"]["cg"][0].get<double>(), 6.1);
  EXPECT_NEAR(j["dimensional"]["volume_m3"].get<double>(), r.volume * 0.06 * 0.06 * 0.06, 1e-15);
  EXPECT_NEAR(j["dimensional"]["reference_area_m2"].get<double>(), pi / 4 * 0.06 * 0.06, 1e-15);
  EXPECT_NEAR(j["dimensional"]["cg_m"][0].get<double>(), 6.1 * 0.06, 1e-15);
  EXPECT_NEAR(j["dimensional"]["wetted_area_m2"]["fin3"].get<double>(), area_of(r, "fin3") * 0.06 * 0.06, 1e-15);
  double sum = 0;
  for (const auto& [n, a] : r.component_area) {
    EXPECT_DOUBLE_EQ(j["wetted_area"][n].get<double>(), a) << n;
    sum += a;
  }
  EXPECT_NEAR(j["wetted_area"]["total"].get<double>(), sum, 1e-12);
  EXPECT_NEAR(j["wetted_area"]["total_without_base"].get<double>(), sum - pi / 4, 1e-6);

  // STEP: one solid with the B-rep's volume when Gmsh opens it again.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::vectorpair v;
  gmsh::model::occ::importShapes((dir_ / step_file).string(), v);
  gmsh::model::occ::synchronize();
  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  double step_volume = 0;
  if (volumes.size() == 1) gmsh::model::occ::getMass(3, volumes[0].second, step_volume);
  gmsh::finalize();
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_NEAR(step_volume / r.volume, 1.0, 1e-6);
}

TEST_F(GeometryBuild, WritesNothingForBadParameters) {
  GeometryConfig c;
  c.fin_te_thickness = 2.0;
  try {
    build_geometry(c, dir_);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.fin_te_thickness = 2: expected a trailing edge that fits the chord"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_));
}

TEST_F(GeometryBuild, KeepsTheOpenMpThreadCount) {
  // Gmsh sets OpenMP to one thread on initialize(); build_geometry restores it.
  GeometryConfig c;
  c.fin_count = 0;
  BuildOptions o;
  o.write_files = false;
  o.points_per_circle = 32;
  o.tolerance = 0.01;
  omp_set_num_threads(3);
  const int before = omp_get_max_threads();
  build_geometry(c, dir_, o);
  EXPECT_EQ(omp_get_max_threads(), before);
  EXPECT_FALSE(fs::exists(dir_));
}

}  // namespace
}  // namespace dynstab::geometry
