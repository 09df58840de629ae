// Face and cell metrics on triangles about each face's node mean, and the owner/neighbour
// face list (see mesh_metrics.hpp for the identities these keep to round-off).
#include "dynstab/mesh_metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "dynstab/errors.hpp"

namespace dynstab::mesh {

namespace {

// CGNS SIDS element face definitions (Elements_t figures), 0-based, outward normals.
constexpr std::array<LocalFace, 6> hexa8_faces{{
    {4, {0, 3, 2, 1}},
    {4, {0, 1, 5, 4}},
    {4, {1, 2, 6, 5}},
    {4, {2, 3, 7, 6}},
    {4, {0, 4, 7, 3}},
    {4, {4, 5, 6, 7}},
}};
constexpr std::array<LocalFace, 5> penta6_faces{{
    {4, {0, 1, 4, 3}},
    {4, {1, 2, 5, 4}},
    {4, {2, 0, 3, 5}},
    {3, {0, 2, 1, -1}},
    {3, {3, 4, 5, -1}},
}};

FaceMetrics face_metrics_of_points(const Vec3* p, int n) {
  FaceMetrics m;
  for_each_triangle(p, n, [&](const FaceTriangle& t) {
    const Vec3 s = t.area();
    m.area += s;
    m.x_flux += t.centroid().dot(s);
    m.mag_area += s.norm();
  });
  // Centre: triangle centroids weighted by their area projected on the face normal
  // (OpenFOAM's face centre; equal to the plain area weighting for a planar face).
  const double mag = m.area.norm();
  if (mag > 0.0) {
    const Vec3 n_hat = m.area / mag;
    double sum_a = 0.0;
    Vec3 sum_ac = Vec3::Zero();
    for_each_triangle(p, n, [&](const FaceTriangle& t) {
      const double a = t.area().dot(n_hat);
      sum_a += a;
      sum_ac += a * t.centroid();
    });
    m.centre = sum_ac / sum_a;
  } else {
    for (int i = 0; i < n; ++i) m.centre += p[i];
    m.centre /= n;
  }
  return m;
}

// Gathers the cell's node positions relative to its node mean.
int gather_cell(const UnstructuredMesh& mesh, index_t c, std::array<Vec3, 8>& p, Vec3& mean) {
  const int n = mesh.cell_size(c);
  if (n != 8 && n != 6)
    throw CheckError("cell " + std::to_string(c) + " has " + std::to_string(n) +
                     " nodes; only HEXA_8 (8) and PENTA_6 (6) are supported");
  const index_t* nodes = mesh.cell_nodes.data() + mesh.cell_offsets[c];
  mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    p[i] = node_position(mesh, nodes[i]);
    mean += p[i];
  }
  mean /= n;
  for (int i = 0; i < n; ++i) p[i] -= mean;
  return n;
}

double corner(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double l = a.norm() * b.norm() * c.norm();
  if (!(l > 0.0)) return 0.0;  // collapsed edge: a degenerate corner
  return a.cross(b).dot(c) / l;
}

}  // namespace

std::span<const LocalFace> local_faces(index_t n_cell_nodes) {
  if (n_cell_nodes == 8) return hexa8_faces;
  if (n_cell_nodes == 6) return penta6_faces;
  throw CheckError("cell with " + std::to_string(n_cell_nodes) +
                   " nodes: only HEXA_8 (8) and PENTA_6 (6) are supported");
}

FaceMetrics face_metrics(const UnstructuredMesh& mesh, std::span<const index_t> nodes) {
  const int n = static_cast<int>(nodes.size());
  if (n != 3 && n != 4)
    throw CheckError("face with " + std::to_string(n) + " nodes: only triangles and quads");
  std::array<Vec3, 4> p;
  for (int i = 0; i < n; ++i) p[i] = node_position(mesh, nodes[i]);
  return face_metrics_of_points(p.data(), n);
}

CellMetrics cell_metrics(const UnstructuredMesh& mesh, index_t c) {
  std::array<Vec3, 8> p;
  Vec3 mean;
  const int n = gather_cell(mesh, c, p, mean);
  CellMetrics m;
  Vec3 moment = Vec3::Zero();  // Σ V_t x̄_t of the tetrahedra (apex: the node mean)
  for (const LocalFace& f : local_faces(n)) {
    std::array<Vec3, 4> q;
    for (int i = 0; i < f.n_nodes; ++i) q[i] = p[f.nodes[i]];
    Vec3 s_face = Vec3::Zero();
    for_each_triangle(q.data(), f.n_nodes, [&](const FaceTriangle& t) {
      const Vec3 s = t.area(), ct = t.centroid();
      const double v = ct.dot(s) / 3.0;  // tetrahedron (mean, triangle), mean at 0
      m.volume += v;
      moment += v * (0.75 * ct);  // tetrahedron centroid: (0 + 3 x̄_t)/4
      s_face += s;
    });
    m.closure += s_face;
    m.area_sum += s_face.norm();
  }
  m.centre = mean + (m.volume != 0.0 ? Vec3(moment / m.volume) : Vec3::Zero());
  return m;
}

double scaled_jacobian(const UnstructuredMesh& mesh, index_t c) {
  std::array<Vec3, 8> p;
  Vec3 mean;
  const int n = gather_cell(mesh, c, p, mean);
  double sj = std::numeric_limits<double>::infinity();
  if (n == 8) {
    // Corners of the bottom face (0..3, counter-clockwise seen from the top) and the top.
    for (int k = 0; k < 4; ++k) {
      const int next = (k + 1) % 4, prev = (k + 3) % 4;
      sj = std::min(sj, corner(p[next] - p[k], p[prev] - p[k], p[k + 4] - p[k]));
      sj = std::min(sj, corner(p[4 + prev] - p[k + 4], p[4 + next] - p[k + 4], p[k] - p[k + 4]));
    }
    // Centre: the principal axes of the trilinear map.
    const Vec3 x1 = (p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7]);
    const Vec3 x2 = (p[3] - p[0]) + (p[2] - p[1]) + (p[7] - p[4]) + (p[6] - p[5]);
    const Vec3 x3 = (p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3]);
    sj = std::min(sj, corner(x1, x2, x3));
  } else {
    const double scale = 2.0 / std::sqrt(3.0);  // an equilateral corner gives 1
    for (int k = 0; k < 3; ++k) {
      const int next = (k + 1) % 3, prev = (k + 2) % 3;
      sj = std::min(sj, scale * corner(p[next] - p[k], p[prev] - p[k], p[k + 3] - p[k]));
      sj = std::min(sj, scale * corner(p[3 + prev] - p[k + 3], p[3 + next] - p[k + 3],
                                       p[k] - p[k + 3]));
    }
  }
  return sj;
}

double boundary_enclosed_volume(const UnstructuredMesh& mesh) {
  double sum = 0.0;
  for (const Patch& patch : mesh.patches) {
    for (index_t f = 0; f < patch.n_faces(); ++f) {
      const auto b = patch.face_offsets[f], e = patch.face_offsets[f + 1];
      sum += face_metrics(mesh, {patch.face_nodes.data() + b, static_cast<std::size_t>(e - b)})
                 .x_flux;
    }
  }
  return sum / 3.0;
}

// --- face list --------------------------------------------------------------------------

namespace {

struct FaceKey {
  std::array<index_t, 4> v;  // sorted nodes, padded with the largest index for a triangle
  bool operator==(const FaceKey&) const = default;
  auto operator<=>(const FaceKey&) const = default;
};

FaceKey make_key(const index_t* nodes, int n) {
  FaceKey k{{std::numeric_limits<index_t>::max(), std::numeric_limits<index_t>::max(),
             std::numeric_limits<index_t>::max(), std::numeric_limits<index_t>::max()}};
  for (int i = 0; i < n; ++i) {  // insertion sort of 3 or 4 entries
    index_t v = nodes[i];
    int j = i;
    for (; j > 0 && k.v[j - 1] > v; --j) k.v[j] = k.v[j - 1];
    k.v[j] = v;
  }
  return k;
}

// A cell's face, packed as cell * 8 + local face.
using CellFace = std::uint32_t;
constexpr index_t max_cells = index_t{1} << 29;

struct CellFaceNodes {
  std::array<index_t, 4> v;
  int n;
};

CellFaceNodes cell_face_nodes(const UnstructuredMesh& mesh, CellFace cf) {
  const auto c = static_cast<index_t>(cf >> 3);
  const LocalFace& lf = local_faces(mesh.cell_size(c))[cf & 7u];
  const index_t* nodes = mesh.cell_nodes.data() + mesh.cell_offsets[c];
  CellFaceNodes out{{0, 0, 0, 0}, lf.n_nodes};
  for (int i = 0; i < lf.n_nodes; ++i) out.v[i] = nodes[lf.nodes[i]];
  return out;
}

std::string describe_cell_face(const UnstructuredMesh& mesh, CellFace cf) {
  const CellFaceNodes fn = cell_face_nodes(mesh, cf);
  std::string s = "cell " + std::to_string(cf >> 3) + " face " + std::to_string(cf & 7u) +
                  " (nodes";
  for (int i = 0; i < fn.n; ++i) s += " " + std::to_string(fn.v[i]);
  return s + ")";
}

// Buckets items by a node index (counting sort): items of node n are
// entries[offsets[n] .. offsets[n+1]).
struct Buckets {
  std::vector<index_t> offsets;
  std::vector<CellFace> entries;
};

template <class MinNodeOf>
Buckets bucket_by_min_node(index_t n_nodes, const std::vector<CellFace>& items,
                           MinNodeOf&& min_node_of) {
  Buckets b;
  b.offsets.assign(static_cast<std::size_t>(n_nodes) + 1, 0);
  std::vector<index_t> key(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    key[i] = min_node_of(items[i]);
    ++b.offsets[key[i] + 1];
  }
  for (index_t n = 0; n < n_nodes; ++n) b.offsets[n + 1] += b.offsets[n];
  std::vector<index_t> fill(b.offsets.begin(), b.offsets.end() - 1);
  b.entries.resize(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) b.entries[fill[key[i]]++] = items[i];
  return b;
}

void check_nodes(const UnstructuredMesh& mesh, const index_t* nodes, int n,
                 const std::string& what) {
  for (int i = 0; i < n; ++i)
    if (nodes[i] < 0 || nodes[i] >= mesh.n_nodes())
      throw CheckError(what + " refers to node " + std::to_string(nodes[i]) + ", outside 0.." +
                       std::to_string(mesh.n_nodes() - 1));
}

}  // namespace

MeshFaces build_faces(const UnstructuredMesh& mesh) {
  const index_t n_cells = mesh.n_cells();
  const index_t n_nodes = mesh.n_nodes();
  if (n_cells >= max_cells)
    throw CheckError("mesh has " + std::to_string(n_cells) + " cells; build_faces supports " +
                     std::to_string(max_cells - 1));
  if (static_cast<index_t>(mesh.cell_nodes.size()) != mesh.cell_offsets.back())
    throw CheckError("mesh cell_offsets end at " + std::to_string(mesh.cell_offsets.back()) +
                     " but cell_nodes has " + std::to_string(mesh.cell_nodes.size()) + " entries");

  // 1. Every cell face, bucketed by its smallest node.
  std::vector<CellFace> all;
  all.reserve(static_cast<std::size_t>(n_cells) * 6);
  for (index_t c = 0; c < n_cells; ++c) {
    const index_t n = mesh.cell_size(c);
    if (n != 8 && n != 6)
      throw CheckError("cell " + std::to_string(c) + " has " + std::to_string(n) +
                       " nodes; only HEXA_8 (8) and PENTA_6 (6) are supported");
    check_nodes(mesh, mesh.cell_nodes.data() + mesh.cell_offsets[c], n,
                "cell " + std::to_string(c));
    const auto nf = static_cast<CellFace>(local_faces(n).size());
    for (CellFace f = 0; f < nf; ++f) all.push_back((static_cast<CellFace>(c) << 3) | f);
  }
  auto min_node = [&](CellFace cf) {
    const CellFaceNodes fn = cell_face_nodes(mesh, cf);
    return *std::min_element(fn.v.begin(), fn.v.begin() + fn.n);
  };
  Buckets buckets = bucket_by_min_node(n_nodes, all, min_node);
  all.clear();
  all.shrink_to_fit();

  // 2. Pair equal keys within each bucket: pairs are internal faces, singles boundary faces.
  std::vector<index_t> int_owner, int_neighbour;
  std::vector<CellFace> int_face, int_neighbour_face;  // the owner's and neighbour's cell face
  std::vector<CellFace> boundary;
  int_owner.reserve(static_cast<std::size_t>(n_cells) * 3);
  int_neighbour.reserve(static_cast<std::size_t>(n_cells) * 3);
  int_face.reserve(static_cast<std::size_t>(n_cells) * 3);
  int_neighbour_face.reserve(static_cast<std::size_t>(n_cells) * 3);
  std::vector<std::pair<FaceKey, CellFace>> local;
  for (index_t node = 0; node < n_nodes; ++node) {
    local.clear();
    for (index_t e = buckets.offsets[node]; e < buckets.offsets[node + 1]; ++e) {
      const CellFace cf = buckets.entries[e];
      const CellFaceNodes fn = cell_face_nodes(mesh, cf);
      local.emplace_back(make_key(fn.v.data(), fn.n), cf);
    }
    std::sort(local.begin(), local.end());
    for (std::size_t i = 0; i < local.size();) {
      std::size_t j = i + 1;
      while (j < local.size() && local[j].first == local[i].first) ++j;
      if (j - i == 1) {
        boundary.push_back(local[i].second);
      } else if (j - i == 2) {
        const CellFace a = local[i].second, b = local[i + 1].second;
        const auto ca = static_cast<index_t>(a >> 3), cb = static_cast<index_t>(b >> 3);
        if (ca == cb)
          throw CheckError(describe_cell_face(mesh, a) + " and its face " +
                           std::to_string(b & 7u) + " are the same face");
        int_owner.push_back(std::min(ca, cb));
        int_neighbour.push_back(std::max(ca, cb));
        int_face.push_back(ca < cb ? a : b);
        int_neighbour_face.push_back(ca < cb ? b : a);
      } else {
        throw CheckError(describe_cell_face(mesh, local[i].second) + " is shared by " +
                         std::to_string(j - i) + " cells");
      }
      i = j;
    }
  }
  buckets = Buckets{};

  MeshFaces out;
  const auto n_internal = static_cast<index_t>(int_owner.size());
  std::size_t n_patch_faces = 0, n_patch_nodes = 0;
  for (const Patch& p : mesh.patches) {
    n_patch_faces += static_cast<std::size_t>(p.n_faces());
    n_patch_nodes += p.face_nodes.size();
  }
  out.face_offsets.reserve(static_cast<std::size_t>(n_internal) + n_patch_faces + 1);
  out.face_nodes.reserve(static_cast<std::size_t>(n_internal) * 4 + n_patch_nodes);
  out.owner.reserve(static_cast<std::size_t>(n_internal) + n_patch_faces);
  out.owner_local_face.reserve(static_cast<std::size_t>(n_internal) + n_patch_faces);

  // 3. Internal faces ordered by owner, then neighbour (counting sort by owner).
  {
    std::vector<index_t> start(static_cast<std::size_t>(n_cells) + 1, 0);
    for (index_t f = 0; f < n_internal; ++f) ++start[int_owner[f] + 1];
    for (index_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
    std::vector<index_t> order(static_cast<std::size_t>(n_internal));
    {
      std::vector<index_t> fill(start.begin(), start.end() - 1);
      for (index_t f = 0; f < n_internal; ++f) order[fill[int_owner[f]]++] = f;
    }
    for (index_t c = 0; c < n_cells; ++c)
      std::sort(order.begin() + start[c], order.begin() + start[c + 1],
                [&](index_t a, index_t b) { return int_neighbour[a] < int_neighbour[b]; });
    out.neighbour.reserve(static_cast<std::size_t>(n_internal));
    out.neighbour_local_face.reserve(static_cast<std::size_t>(n_internal));
    for (index_t k = 0; k < n_internal; ++k) {
      const index_t f = order[k];
      const CellFaceNodes fn = cell_face_nodes(mesh, int_face[f]);
      out.face_nodes.insert(out.face_nodes.end(), fn.v.begin(), fn.v.begin() + fn.n);
      out.face_offsets.push_back(static_cast<index_t>(out.face_nodes.size()));
      out.owner.push_back(int_owner[f]);
      out.neighbour.push_back(int_neighbour[f]);
      out.owner_local_face.push_back(static_cast<std::uint8_t>(int_face[f] & 7u));
      out.neighbour_local_face.push_back(static_cast<std::uint8_t>(int_neighbour_face[f] & 7u));
    }
  }
  int_owner = {};
  int_neighbour = {};
  int_face = {};
  int_neighbour_face = {};

  // 4. Boundary faces: find each patch face among the unpaired cell faces.
  Buckets bnd = bucket_by_min_node(n_nodes, boundary, min_node);
  std::vector<bool> used(bnd.entries.size(), false);
  out.patch_start.assign(1, 0);
  for (const Patch& patch : mesh.patches) {
    if (patch.face_offsets.empty() || patch.face_offsets.front() != 0 ||
        static_cast<std::size_t>(patch.face_offsets.back()) != patch.face_nodes.size())
      throw CheckError("patch '" + patch.family + "': face_offsets do not span face_nodes");
    for (index_t k = 0; k < patch.n_faces(); ++k) {
      const index_t* nodes = patch.face_nodes.data() + patch.face_offsets[k];
      const int n = patch.face_offsets[k + 1] - patch.face_offsets[k];
      const std::string what = "patch '" + patch.family + "' face " + std::to_string(k);
      if (n != 3 && n != 4)
        throw CheckError(what + " has " + std::to_string(n) + " nodes; only 3 or 4");
      check_nodes(mesh, nodes, n, what);
      const FaceKey key = make_key(nodes, n);
      index_t found = -1;
      for (index_t e = bnd.offsets[key.v[0]]; e < bnd.offsets[key.v[0] + 1]; ++e) {
        const CellFaceNodes fn = cell_face_nodes(mesh, bnd.entries[e]);
        if (make_key(fn.v.data(), fn.n) == key) {
          found = e;
          break;
        }
      }
      if (found < 0) throw CheckError(what + " is not a boundary face of any cell");
      if (used[found]) throw CheckError(what + " is listed twice among the patches");
      used[found] = true;
      // The patch face must be the cell's outward face, possibly starting at another node.
      const CellFaceNodes fn = cell_face_nodes(mesh, bnd.entries[found]);
      const int pos = static_cast<int>(std::find(fn.v.begin(), fn.v.begin() + n, nodes[0]) -
                                       fn.v.begin());
      for (int i = 0; i < n; ++i)
        if (fn.v[(pos + i) % n] != nodes[i])
          throw CheckError(what + " is ordered into the domain (its normal must point out of " +
                           describe_cell_face(mesh, bnd.entries[found]) + ")");
      out.face_nodes.insert(out.face_nodes.end(), nodes, nodes + n);
      out.face_offsets.push_back(static_cast<index_t>(out.face_nodes.size()));
      out.owner.push_back(static_cast<index_t>(bnd.entries[found] >> 3));
      out.owner_local_face.push_back(static_cast<std::uint8_t>(bnd.entries[found] & 7u));
    }
    out.patch_start.push_back(out.patch_start.back() + patch.n_faces());
  }
  const auto n_unused = std::count(used.begin(), used.end(), false);
  if (n_unused > 0) {
    const auto first = std::find(used.begin(), used.end(), false) - used.begin();
    throw CheckError(std::to_string(n_unused) + " boundary faces are in no patch, e.g. " +
                     describe_cell_face(mesh, bnd.entries[first]));
  }
  return out;
}

MeshGeometry compute_geometry(const UnstructuredMesh& mesh, const MeshFaces& faces) {
  MeshGeometry g;
  const index_t n_cells = mesh.n_cells();
  const index_t n_faces = faces.n_faces();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto* v : {&g.cell_volume, &g.cell_cx, &g.cell_cy, &g.cell_cz})
    v->assign(static_cast<std::size_t>(n_cells), nan);
  for (auto* v : {&g.face_sx, &g.face_sy, &g.face_sz, &g.face_cx, &g.face_cy, &g.face_cz})
    v->assign(static_cast<std::size_t>(n_faces), nan);
  // Cell sizes were checked by build_faces, so no exception leaves the parallel loops.
#pragma omp parallel for schedule(static)
  for (index_t c = 0; c < n_cells; ++c) {
    const CellMetrics m = cell_metrics(mesh, c);
    g.cell_volume[c] = m.volume;
    g.cell_cx[c] = m.centre.x();
    g.cell_cy[c] = m.centre.y();
    g.cell_cz[c] = m.centre.z();
  }
#pragma omp parallel for schedule(static)
  for (index_t f = 0; f < n_faces; ++f) {
    const FaceMetrics m = face_metrics(mesh, faces.nodes(f));
    g.face_sx[f] = m.area.x();
    g.face_sy[f] = m.area.y();
    g.face_sz[f] = m.area.z();
    g.face_cx[f] = m.centre.x();
    g.face_cy[f] = m.centre.y();
    g.face_cz[f] = m.centre.z();
  }
  return g;
}

}  // namespace dynstab::mesh
