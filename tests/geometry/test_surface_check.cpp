// check_surface on small closed surfaces with known volume and area, and on deliberately
// broken ones: each failure names its check, a location and a component.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry {
namespace {

// Regular octahedron with vertices at distance a from the origin (shifted by dx along x),
// outward triangles; component "body". Volume 4a³/3, area 4√3 a².
TriangleSurface octahedron(double a = 1.0, double dx = 0.0) {
  TriangleSurface s;
  s.points = {{dx + a, 0, 0}, {dx - a, 0, 0}, {dx, a, 0}, {dx, -a, 0}, {dx, 0, a}, {dx, 0, -a}};
  // +x=0 −x=1 +y=2 −y=3 +z=4 −z=5; (+x,+y,+z) is counter-clockwise seen from outside.
  s.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  s.component.assign(8, 0);
  s.component_names = {"body"};
  return s;
}

// Two octahedra in one surface, the second as component "fin1".
TriangleSurface two(const TriangleSurface& a, const TriangleSurface& b) {
  TriangleSurface s = a;
  s.component_names.push_back("fin1");
  const std::size_t off = s.points.size();
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (const auto& t : b.triangles) {
    s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
    s.component.push_back(1);
  }
  return s;
}

std::string failure_of(const TriangleSurface& s) {
  try {
    check_surface(s, "surface.stl");
  } catch (const CheckError& e) {
    return e.what();
  }
  return "";
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(SurfaceCheck, MeasuresTheVolumeAndAreaOfAClosedOctahedron) {
  const SurfaceMeasures m = check_surface(octahedron(2.0), "oct");
  EXPECT_NEAR(m.volume, 4.0 * 8 / 3, 1e-12);
  EXPECT_NEAR(m.area, 4 * std::sqrt(3.0) * 4, 1e-12);
  ASSERT_EQ(m.component_area.size(), 1u);
  EXPECT_NEAR(m.component_area[0], m.area, 1e-15);
}

TEST(SurfaceCheck, FindsTheHoleWhereATriangleWasRemoved) {
  TriangleSurface s = octahedron();
  s.triangles.pop_back();
  s.component.pop_back();
  const std::string e = failure_of(s);
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'closed' failed at (")) << e;
  EXPECT_NE(e.find("in body: an edge with one triangle"), std::string::npos) << e;
}

TEST(SurfaceCheck, FindsATriangleWithTheWrongOrientation) {
  TriangleSurface s = octahedron();
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  const std::string e = failure_of(s);
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'consistent orientation' failed at (")) << e;
}

TEST(SurfaceCheck, FindsNormalsPointingIntoTheBody) {
  TriangleSurface s = octahedron();
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  const std::string e = failure_of(s);
  EXPECT_EQ(e, "surface.stl: surface check 'outward orientation' failed at (1, 0, 0) in body: the normals point into "
               "the body (enclosed volume -1.33333)");
}

TEST(SurfaceCheck, FindsAnEdgeSharedByFourTriangles) {
  TriangleSurface s = octahedron();
  s.triangles.push_back(s.triangles[0]);  // a duplicate, then its reverse
  s.triangles.push_back({s.triangles[0][0], s.triangles[0][2], s.triangles[0][1]});
  s.component.resize(s.triangles.size(), 0);
  const std::string e = failure_of(s);
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'manifold' failed at (")) << e;
  EXPECT_NE(e.find("an edge shared by 4 triangles"), std::string::npos) << e;
}

TEST(SurfaceCheck, FindsTwoSolidsTouchingAtOneVertex) {
  TriangleSurface s = two(octahedron(), octahedron(1.0, 2.0));
  // Weld the second's −x vertex (2 − 1 = 1, 0, 0) onto the first's +x vertex.
  for (auto& t : s.triangles)
    for (auto& i : t)
      if (i == 7) i = 0;
  const std::string e = failure_of(s);
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'manifold' failed at (1, 0, 0) in ")) << e;
  EXPECT_NE(e.find("2 separate fans"), std::string::npos) << e;
}

TEST(SurfaceCheck, FindsSelfIntersectingSolids) {
  const std::string e = failure_of(two(octahedron(), octahedron(1.0, 0.5)));
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'no self-intersection' failed at (")) << e;
  EXPECT_NE(e.find("pairs of triangles intersect"), std::string::npos) << e;
  EXPECT_NE(e.find("fin1"), std::string::npos) << e;  // one triangle of each solid
  EXPECT_NE(e.find("body"), std::string::npos) << e;
}

TEST(SurfaceCheck, FindsADegenerateTriangle) {
  TriangleSurface s = octahedron();
  s.triangles[2][1] = s.triangles[2][0];
  const std::string e = failure_of(s);
  EXPECT_TRUE(starts_with(e, "surface.stl: surface check 'no degenerate triangle' failed at (")) << e;
}

TEST(Stl, RoundTripWeldsSharedVerticesAndKeepsComponents) {
  const TriangleSurface a = two(octahedron(1.0 / 3.0), octahedron(0.1, 5.0));
  const TriangleSurface b = parse_stl(format_stl(a), "mem");
  EXPECT_EQ(b.component_names, a.component_names);
  EXPECT_EQ(b.points.size(), a.points.size());  // welded: 12, not 3 per facet
  EXPECT_EQ(b.triangles.size(), a.triangles.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    EXPECT_EQ(b.component[t], a.component[t]);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(b.points[b.triangles[t][k]], a.points[a.triangles[t][k]]);  // bit-identical
  }
  EXPECT_NEAR(check_surface(b, "mem").volume, 4.0 / 81 + 4e-3 / 3, 1e-14);
}

TEST(Stl, RejectsTextThatIsNotAsciiStl) {
  EXPECT_THROW(parse_stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0\n", "bad.stl"), IoError);
  EXPECT_THROW(parse_stl("", "empty.stl"), IoError);
  try {
    parse_stl("solid x\nfacet nromal 0 0 1\n", "bad.stl");
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "bad.stl:2: not an ASCII STL: expected 'normal', got 'nromal'");
  }
}

}  // namespace
}  // namespace dynstab::geometry
