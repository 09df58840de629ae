// CGAL checks of the triangulated surface (closed, manifold, oriented, no self-intersection)
// and its volume and areas (CGAL::Polygon_mesh_processing).
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

class Failure {
 public:
  Failure(const TriangleSurface& s, const std::string& where) : s_(s), where_(where) {}

  [[noreturn]] void at_point(const char* check, std::size_t point, std::size_t triangle, const std::string& what) const {
    const auto& p = s_.points[point];
    char buf[120];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
    throw CheckError(where_ + ": surface check '" + check + "' failed at " + buf + " in " +
                     s_.component_names[s_.component[triangle]] + ": " + what);
  }
  [[noreturn]] void at_edge(const char* check, std::size_t a, std::size_t b, std::size_t triangle,
                            const std::string& what) const {
    const auto& p = s_.points[a];
    const auto& q = s_.points[b];
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", 0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2]));
    throw CheckError(where_ + ": surface check '" + check + "' failed at " + buf + " in " +
                     s_.component_names[s_.component[triangle]] + ": " + what);
  }

 private:
  const TriangleSurface& s_;
  const std::string& where_;
};

struct EdgeUse {
  int forward = 0, backward = 0;  // uses traversing min→max and max→min
  std::size_t triangle = 0;
};

}  // namespace

SurfaceMeasures check_surface(const TriangleSurface& s, const std::string& where) {
  const Failure fail(s, where);
  const std::size_t n_p = s.points.size(), n_t = s.triangles.size();
  auto point = [&](std::size_t i) { return Point(s.points[i][0], s.points[i][1], s.points[i][2]); };

  // 1. Degenerate triangles (repeated or collinear corners, exact predicate).
  for (std::size_t t = 0; t < n_t; ++t) {
    const auto& v = s.triangles[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || CGAL::collinear(point(v[0]), point(v[1]), point(v[2])))
      fail.at_point("no degenerate triangle", v[0], t, "triangle " + std::to_string(t) + " has no area");
  }

  // 2. Edge uses: closed (2 uses), manifold (no more), consistent (opposite directions).
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(3 * n_t / 2 + 1);
  for (std::size_t t = 0; t < n_t; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = s.triangles[t][k], b = s.triangles[t][(k + 1) % 3];
      EdgeUse& e = edges[std::min(a, b) * static_cast<std::uint64_t>(n_p) + std::max(a, b)];
      (a < b ? e.forward : e.backward) += 1;
      e.triangle = t;
    }
  const char* order[] = {"closed", "manifold", "consistent orientation"};
  for (const char* check : order)
    for (const auto& [key, e] : edges) {
      const std::size_t a = key / n_p, b = key % n_p;
      const int uses = e.forward + e.backward;
      if (check == order[0] && uses == 1)
        fail.at_edge(check, a, b, e.triangle, "an edge with one triangle (a hole in the surface)");
      if (check == order[1] && uses > 2)
        fail.at_edge(check, a, b, e.triangle, "an edge shared by " + std::to_string(uses) + " triangles");
      if (check == order[2] && uses == 2 && e.forward != 1)
        fail.at_edge(check, a, b, e.triangle, "two triangles traverse their shared edge in the same direction");
    }

  // 3. Manifold vertices: the triangles around each vertex form one fan (connected through
  //    the edges at that vertex).
  {
    std::vector<std::size_t> start(n_p + 1, 0), around(3 * n_t);
    for (const auto& v : s.triangles)
      for (std::size_t i : v) ++start[i + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < n_t; ++t)
      for (std::size_t i : s.triangles[t]) around[fill[i]++] = t;
    std::vector<std::size_t> parent;
    for (std::size_t v = 0; v < n_p; ++v) {
      const std::size_t b = start[v], n = start[v + 1] - b;
      if (n == 0) continue;
      parent.resize(n);
      std::iota(parent.begin(), parent.end(), 0);
      auto find = [&](std::size_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
      };
      std::size_t groups = n;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          // Triangles i and j around v share an edge at v when they share another corner.
          const auto& ti = s.triangles[around[b + i]];
          const auto& tj = s.triangles[around[b + j]];
          bool share = false;
          for (std::size_t x : ti)
            if (x != v && (x == tj[0] || x == tj[1] || x == tj[2])) share = true;
          if (share && find(i) != find(j)) {
            parent[find(i)] = find(j);
            --groups;
          }
        }
      if (groups > 1)
        fail.at_point("manifold", v, around[b],
                      "a vertex where " + std::to_string(groups) + " separate fans of triangles meet");
    }
  }

  // 4. The surface as a CGAL halfedge mesh.
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vid(n_p);
  for (std::size_t i = 0; i < n_p; ++i) vid[i] = mesh.add_vertex(point(i));
  for (std::size_t t = 0; t < n_t; ++t) {
    const auto& v = s.triangles[t];
    if (mesh.add_face(vid[v[0]], vid[v[1]], vid[v[2]]) == Mesh::null_face())
      fail.at_point("manifold", v[0], t, "CGAL::Surface_mesh cannot add triangle " + std::to_string(t));
  }

  // 5. Self-intersections (exact predicates); faces are added in triangle order, so a face
  //    index is the triangle index.
  if (PMP::does_self_intersect(mesh)) {
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    PMP::self_intersections(faces(mesh), mesh, std::back_inserter(pairs));
    const std::size_t t = pairs.empty() ? 0 : static_cast<std::size_t>(pairs.front().first);
    const std::size_t u = pairs.empty() ? 0 : static_cast<std::size_t>(pairs.front().second);
    fail.at_point("no self-intersection", s.triangles[t][0], t,
                  std::to_string(pairs.size()) + " pairs of triangles intersect, e.g. triangle " + std::to_string(t) +
                      " and triangle " + std::to_string(u) + " (" + s.component_names[s.component[u]] + ")");
  }

  // 6. Outward orientation: positive enclosed volume and CGAL's extreme-vertex test.
  SurfaceMeasures m;
  m.volume = PMP::volume(mesh);
  if (!(m.volume > 0) || !PMP::is_outward_oriented(mesh)) {
    const std::size_t far = static_cast<std::size_t>(
        std::max_element(s.points.begin(), s.points.end(), [](const auto& p, const auto& q) { return p[0] < q[0]; }) -
        s.points.begin());
    std::size_t t = 0;
    while (t + 1 < n_t && std::find(s.triangles[t].begin(), s.triangles[t].end(), far) == s.triangles[t].end()) ++t;
    char buf[80];
    std::snprintf(buf, sizeof buf, "%.6g", m.volume);
    fail.at_point("outward orientation", far, t, std::string("the normals point into the body (enclosed volume ") + buf + ")");
  }

  // 7. Areas per component.
  m.component_area.assign(s.component_names.size(), 0.0);
  for (Mesh::Face_index f : faces(mesh))
    m.component_area[s.component[static_cast<std::size_t>(f)]] += PMP::face_area(f, mesh);
  m.area = std::accumulate(m.component_area.begin(), m.component_area.end(), 0.0);
  return m;
}

}  // namespace dynstab::geometry
