// Face list and metrics of the finite-volume mesh (see dynstab/solver/fv_mesh.hpp).
#include "dynstab/solver/fv_mesh.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "dynstab/errors.hpp"

namespace dynstab::solver {

namespace {

using Vec3 = Eigen::Vector3d;

struct LocalFace {
  int n;
  std::array<int, 4> v;
};
// CGNS SIDS face definitions, outward for a positive-volume cell.
constexpr std::array<LocalFace, 6> hexa_faces = {{{4, {0, 3, 2, 1}},
                                                 {4, {0, 1, 5, 4}},
                                                 {4, {1, 2, 6, 5}},
                                                 {4, {2, 3, 7, 6}},
                                                 {4, {0, 4, 7, 3}},
                                                 {4, {4, 5, 6, 7}}}};
constexpr std::array<LocalFace, 5> penta_faces = {{{4, {0, 1, 4, 3}},
                                                  {4, {1, 2, 5, 4}},
                                                  {4, {2, 0, 3, 5}},
                                                  {3, {0, 2, 1, 0}},
                                                  {3, {3, 4, 5, 0}}}};

int n_local_faces(index_t n_nodes) { return n_nodes == 8 ? 6 : 5; }
const LocalFace& local_face(index_t n_nodes, int k) {
  return n_nodes == 8 ? hexa_faces[static_cast<std::size_t>(k)] : penta_faces[static_cast<std::size_t>(k)];
}

using Key = std::array<index_t, 4>;
struct FaceRef {
  Key key;
  index_t cell;  // input numbering
  int local;
};

Vec3 node(const mesh::UnstructuredMesh& m, index_t i) { return {m.x[i], m.y[i], m.z[i]}; }

/// Nodes of local face k of input cell c, in the cell's outward order.
int face_nodes(const mesh::UnstructuredMesh& m, index_t c, int k, std::array<index_t, 4>& out) {
  const index_t* cn = m.cell_nodes.data() + m.cell_offsets[c];
  const LocalFace& lf = local_face(m.cell_size(c), k);
  for (int i = 0; i < lf.n; ++i) out[static_cast<std::size_t>(i)] = cn[lf.v[static_cast<std::size_t>(i)]];
  return lf.n;
}

Key make_key(const std::array<index_t, 4>& nodes, int n) {
  Key k{nodes[0], nodes[1], nodes[2], n == 4 ? nodes[3] : std::numeric_limits<index_t>::max()};
  // Sorting network for 4 (the padding sorts last for a triangle).
  auto cs = [&k](int a, int b) {
    if (k[static_cast<std::size_t>(b)] < k[static_cast<std::size_t>(a)])
      std::swap(k[static_cast<std::size_t>(a)], k[static_cast<std::size_t>(b)]);
  };
  cs(0, 1), cs(2, 3), cs(0, 2), cs(1, 3), cs(1, 2);
  return k;
}

/// Triangles of a face about the mean of its nodes; calls tri(a, b, c) for each, outward order.
template <class Tri>
void for_each_triangle(const mesh::UnstructuredMesh& m, const std::array<index_t, 4>& nodes, int n,
                       Tri&& tri) {
  if (n == 3) {
    tri(node(m, nodes[0]), node(m, nodes[1]), node(m, nodes[2]));
    return;
  }
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) mean += node(m, nodes[static_cast<std::size_t>(i)]);
  mean /= n;
  for (int i = 0; i < n; ++i)
    tri(mean, node(m, nodes[static_cast<std::size_t>(i)]), node(m, nodes[static_cast<std::size_t>((i + 1) % n)]));
}

/// Reverse Cuthill–McKee order of the cell graph: new_of_old.
std::vector<index_t> rcm_order(index_t n, const std::vector<std::pair<index_t, index_t>>& edges) {
  std::vector<index_t> deg(static_cast<std::size_t>(n), 0);
  for (const auto& [a, b] : edges) {
    ++deg[static_cast<std::size_t>(a)];
    ++deg[static_cast<std::size_t>(b)];
  }
  std::vector<index_t> off(static_cast<std::size_t>(n) + 1, 0);
  for (index_t i = 0; i < n; ++i) off[static_cast<std::size_t>(i) + 1] = off[static_cast<std::size_t>(i)] + deg[static_cast<std::size_t>(i)];
  std::vector<index_t> adj(static_cast<std::size_t>(off.back()));
  std::vector<index_t> fill(off.begin(), off.end() - 1);
  for (const auto& [a, b] : edges) {
    adj[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    adj[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  }
  for (index_t i = 0; i < n; ++i)
    std::sort(adj.begin() + off[static_cast<std::size_t>(i)], adj.begin() + off[static_cast<std::size_t>(i) + 1],
              [&](index_t x, index_t y) {
                return deg[static_cast<std::size_t>(x)] != deg[static_cast<std::size_t>(y)]
                           ? deg[static_cast<std::size_t>(x)] < deg[static_cast<std::size_t>(y)]
                           : x < y;
              });

  std::vector<index_t> order;
  order.reserve(static_cast<std::size_t>(n));
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<index_t> level(static_cast<std::size_t>(n), 0);
  auto bfs = [&](index_t start, std::vector<index_t>& out) {
    // Breadth-first from start over unseen cells; marks them seen, appends to out.
    const std::size_t first = out.size();
    out.push_back(start);
    seen[static_cast<std::size_t>(start)] = 1;
    for (std::size_t q = first; q < out.size(); ++q) {
      const index_t c = out[q];
      for (index_t e = off[static_cast<std::size_t>(c)]; e < off[static_cast<std::size_t>(c) + 1]; ++e) {
        const index_t nb = adj[static_cast<std::size_t>(e)];
        if (!seen[static_cast<std::size_t>(nb)]) {
          seen[static_cast<std::size_t>(nb)] = 1;
          level[static_cast<std::size_t>(nb)] = level[static_cast<std::size_t>(c)] + 1;
          out.push_back(nb);
        }
      }
    }
  };
  std::vector<index_t> probe;
  for (index_t s = 0; s < n; ++s) {
    if (seen[static_cast<std::size_t>(s)]) continue;
    // Pseudo-peripheral start: the last cell reached (smallest degree at the deepest level)
    // from a first sweep, then the real sweep from there.
    probe.clear();
    level[static_cast<std::size_t>(s)] = 0;
    bfs(s, probe);
    index_t start = probe.back();
    const index_t deepest = level[static_cast<std::size_t>(start)];
    for (auto it = probe.rbegin(); it != probe.rend() && level[static_cast<std::size_t>(*it)] == deepest; ++it)
      if (deg[static_cast<std::size_t>(*it)] < deg[static_cast<std::size_t>(start)]) start = *it;
    for (index_t c : probe) seen[static_cast<std::size_t>(c)] = 0;
    level[static_cast<std::size_t>(start)] = 0;
    bfs(start, order);
  }
  std::vector<index_t> new_of_old(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i) new_of_old[static_cast<std::size_t>(order[static_cast<std::size_t>(n - 1 - i)])] = i;
  return new_of_old;
}

}  // namespace

std::size_t FvMesh::memory_bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return b(owner) + b(neighbour) + b(sx) + b(sy) + b(sz) + b(gx) + b(gy) + b(gz) + b(weight) +
         b(volume) + b(cx) + b(cy) + b(cz) + b(cell_face_offsets) + b(cell_faces) + b(bcx) + b(bcy) +
         b(bcz) + b(cell_from_mesh);
}

FvMesh build_fv_mesh(const mesh::UnstructuredMesh& m, CellOrdering ordering) {
  const index_t n_cells = m.n_cells();
  if (n_cells <= 0) throw CheckError("solver mesh: the mesh has no cells");

  // 1. Every cell face with its sorted node key.
  std::vector<FaceRef> refs;
  refs.reserve(static_cast<std::size_t>(n_cells) * 6);
  std::array<index_t, 4> nodes{};
  for (index_t c = 0; c < n_cells; ++c) {
    const index_t sz = m.cell_size(c);
    if (sz != 8 && sz != 6)
      throw CheckError("solver mesh: cell " + std::to_string(c) + " has " + std::to_string(sz) +
                       " nodes; only HEXA_8 and PENTA_6 cells are supported");
    for (int k = 0; k < n_local_faces(sz); ++k) {
      const int n = face_nodes(m, c, k, nodes);
      refs.push_back({make_key(nodes, n), c, k});
    }
  }
  std::sort(refs.begin(), refs.end(), [](const FaceRef& a, const FaceRef& b) {
    return a.key != b.key ? a.key < b.key : a.cell < b.cell;
  });

  // 2. Pair equal keys: interior faces; singles are boundary faces.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // indices into refs
  std::vector<char> claimed(refs.size(), 0);
  for (std::size_t i = 0; i < refs.size();) {
    std::size_t j = i + 1;
    while (j < refs.size() && refs[j].key == refs[i].key) ++j;
    if (j - i > 2)
      throw CheckError("solver mesh: a face of cell " + std::to_string(refs[i].cell) + " is shared by " +
                       std::to_string(j - i) + " cells");
    if (j - i == 2) {
      pairs.emplace_back(i, i + 1);
      claimed[i] = claimed[i + 1] = 1;
    }
    i = j;
  }

  // 3. Cell order.
  FvMesh fv;
  fv.n_cells = n_cells;
  std::vector<index_t> new_of_old(static_cast<std::size_t>(n_cells));
  if (ordering == CellOrdering::reverse_cuthill_mckee) {
    std::vector<std::pair<index_t, index_t>> edges;
    edges.reserve(pairs.size());
    for (const auto& [a, b] : pairs) edges.emplace_back(refs[a].cell, refs[b].cell);
    new_of_old = rcm_order(n_cells, edges);
  } else {
    std::iota(new_of_old.begin(), new_of_old.end(), 0);
  }
  fv.cell_from_mesh.resize(static_cast<std::size_t>(n_cells));
  for (index_t c = 0; c < n_cells; ++c) fv.cell_from_mesh[static_cast<std::size_t>(new_of_old[static_cast<std::size_t>(c)])] = c;

  // 4. Face list: interior faces sorted by (owner, neighbour), then patches in order. Each
  //    face keeps the reference of the cell face whose node order gives its orientation.
  struct Face {
    index_t owner, neighbour;
    std::size_t ref;  // refs index of the owner's face
  };
  std::vector<Face> faces;
  faces.reserve(pairs.size());
  for (const auto& [a, b] : pairs) {
    const index_t na = new_of_old[static_cast<std::size_t>(refs[a].cell)];
    const index_t nb = new_of_old[static_cast<std::size_t>(refs[b].cell)];
    if (na == nb)
      throw CheckError("solver mesh: cell " + std::to_string(refs[a].cell) + " has two coincident faces");
    faces.push_back(na < nb ? Face{na, nb, a} : Face{nb, na, b});
  }
  std::sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) {
    return x.owner != y.owner ? x.owner < y.owner : x.neighbour < y.neighbour;
  });
  fv.n_interior_faces = static_cast<index_t>(faces.size());

  for (const mesh::Patch& patch : m.patches) {
    FvPatch fp;
    fp.family = patch.family;
    fp.kind = patch.kind;
    fp.begin = static_cast<index_t>(faces.size());
    for (index_t pf = 0; pf < patch.n_faces(); ++pf) {
      const index_t b = patch.face_offsets[static_cast<std::size_t>(pf)];
      const int n = patch.face_offsets[static_cast<std::size_t>(pf) + 1] - b;
      if (n != 3 && n != 4)
        throw CheckError("solver mesh: patch " + patch.family + " face " + std::to_string(pf) + " has " +
                         std::to_string(n) + " nodes");
      for (int i = 0; i < n; ++i) nodes[static_cast<std::size_t>(i)] = patch.face_nodes[static_cast<std::size_t>(b + i)];
      const Key key = make_key(nodes, n);
      auto it = std::lower_bound(refs.begin(), refs.end(), key,
                                 [](const FaceRef& r, const Key& k) { return r.key < k; });
      if (it == refs.end() || it->key != key)
        throw CheckError("solver mesh: patch " + patch.family + " face " + std::to_string(pf) +
                         " is no face of any cell");
      const std::size_t r = static_cast<std::size_t>(it - refs.begin());
      if (claimed[r])
        throw CheckError("solver mesh: patch " + patch.family + " face " + std::to_string(pf) +
                         " is an interior face or listed twice");
      claimed[r] = 1;
      faces.push_back({new_of_old[static_cast<std::size_t>(it->cell)], -1, r});
    }
    fp.end = static_cast<index_t>(faces.size());
    fv.patches.push_back(fp);
  }
  for (std::size_t r = 0; r < refs.size(); ++r)
    if (!claimed[r])
      throw CheckError("solver mesh: face " + std::to_string(refs[r].local) + " of cell " +
                       std::to_string(refs[r].cell) + " is on the boundary but in no patch");
  fv.n_faces = static_cast<index_t>(faces.size());

  // 5. Face geometry, from the owner's outward node order.
  const std::size_t nf = faces.size(), ni = static_cast<std::size_t>(fv.n_interior_faces);
  fv.owner.resize(nf);
  fv.neighbour.resize(ni);
  for (auto* v : {&fv.sx, &fv.sy, &fv.sz, &fv.gx, &fv.gy, &fv.gz}) v->resize(nf);
  for (auto* v : {&fv.bcx, &fv.bcy, &fv.bcz}) v->resize(nf - ni);
  std::vector<double> fcx(nf), fcy(nf), fcz(nf);
  parallel_for(static_cast<index_t>(nf), [&](index_t f) {
    const Face& face = faces[static_cast<std::size_t>(f)];
    std::array<index_t, 4> fn{};
    const int n = face_nodes(m, refs[face.ref].cell, refs[face.ref].local, fn);
    Vec3 s = Vec3::Zero(), g = Vec3::Zero(), xa = Vec3::Zero();
    double a_sum = 0.0;
    for_each_triangle(m, fn, n, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
      const Vec3 st = 0.5 * (b - a).cross(c - a);
      const Vec3 xt = (a + b + c) / 3.0;
      s += st;
      g += xt.cross(st);
      xa += st.norm() * xt;
      a_sum += st.norm();
    });
    const std::size_t i = static_cast<std::size_t>(f);
    fv.owner[i] = face.owner;
    if (i < ni) fv.neighbour[i] = face.neighbour;
    fv.sx[i] = s.x(), fv.sy[i] = s.y(), fv.sz[i] = s.z();
    fv.gx[i] = g.x(), fv.gy[i] = g.y(), fv.gz[i] = g.z();
    const Vec3 xc = a_sum > 0.0 ? Vec3(xa / a_sum) : Vec3::Zero();
    fcx[i] = xc.x(), fcy[i] = xc.y(), fcz[i] = xc.z();
    if (i >= ni) fv.bcx[i - ni] = xc.x(), fv.bcy[i - ni] = xc.y(), fv.bcz[i - ni] = xc.z();
  });

  // 6. Cell volumes and centroids: tetrahedra from the cell's node mean to every face
  //    triangle (cell's own outward order).
  fv.volume.resize(static_cast<std::size_t>(n_cells));
  for (auto* v : {&fv.cx, &fv.cy, &fv.cz}) v->resize(static_cast<std::size_t>(n_cells));
  parallel_for(n_cells, [&](index_t c_new) {
    const index_t c = fv.cell_from_mesh[static_cast<std::size_t>(c_new)];
    const index_t sz = m.cell_size(c);
    Vec3 ref = Vec3::Zero();
    for (index_t i = 0; i < sz; ++i) ref += node(m, m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c] + i)]);
    ref /= sz;
    double vol = 0.0;
    Vec3 moment = Vec3::Zero();
    std::array<index_t, 4> fn{};
    for (int k = 0; k < n_local_faces(sz); ++k) {
      const int n = face_nodes(m, c, k, fn);
      for_each_triangle(m, fn, n, [&](const Vec3& a, const Vec3& b, const Vec3& cc) {
        const double v = (a - ref).dot((b - ref).cross(cc - ref)) / 6.0;
        vol += v;
        moment += v * (ref + a + b + cc) / 4.0;
      });
    }
    const std::size_t i = static_cast<std::size_t>(c_new);
    fv.volume[i] = vol;
    const Vec3 cen = vol != 0.0 ? Vec3(moment / vol) : ref;
    fv.cx[i] = cen.x(), fv.cy[i] = cen.y(), fv.cz[i] = cen.z();
  });
  for (index_t c = 0; c < n_cells; ++c)
    if (!(fv.volume[static_cast<std::size_t>(c)] > 0.0))
      throw CheckError("solver mesh: cell " + std::to_string(fv.cell_from_mesh[static_cast<std::size_t>(c)]) +
                       " has volume " + std::to_string(fv.volume[static_cast<std::size_t>(c)]) +
                       " (expected > 0; inverted or degenerate cell)");

  // 7. Interpolation weights (OpenFOAM's surfaceInterpolation::makeWeights).
  fv.weight.resize(ni);
  parallel_for(fv.n_interior_faces, [&](index_t f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const std::size_t o = static_cast<std::size_t>(fv.owner[i]), nb = static_cast<std::size_t>(fv.neighbour[i]);
    const double d_own = fv.sx[i] * (fcx[i] - fv.cx[o]) + fv.sy[i] * (fcy[i] - fv.cy[o]) + fv.sz[i] * (fcz[i] - fv.cz[o]);
    const double d_nei = fv.sx[i] * (fv.cx[nb] - fcx[i]) + fv.sy[i] * (fv.cy[nb] - fcy[i]) + fv.sz[i] * (fv.cz[nb] - fcz[i]);
    const double sum = d_own + d_nei;
    fv.weight[i] = std::abs(sum) > 0.0 ? std::clamp(d_nei / sum, 0.0, 1.0) : 0.5;
  });

  // 8. Cell → face CSR (ascending face index per cell; ~f marks the neighbour side).
  fv.cell_face_offsets.assign(static_cast<std::size_t>(n_cells) + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    ++fv.cell_face_offsets[static_cast<std::size_t>(fv.owner[f]) + 1];
    if (f < ni) ++fv.cell_face_offsets[static_cast<std::size_t>(fv.neighbour[f]) + 1];
  }
  std::partial_sum(fv.cell_face_offsets.begin(), fv.cell_face_offsets.end(), fv.cell_face_offsets.begin());
  fv.cell_faces.resize(static_cast<std::size_t>(fv.cell_face_offsets.back()));
  std::vector<index_t> fill(fv.cell_face_offsets.begin(), fv.cell_face_offsets.end() - 1);
  for (std::size_t f = 0; f < nf; ++f) {
    const index_t fi = static_cast<index_t>(f);
    fv.cell_faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(fv.owner[f])]++)] = fi;
    if (f < ni) fv.cell_faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(fv.neighbour[f])]++)] = ~fi;
  }
  for (index_t c = 0; c < n_cells; ++c)
    std::sort(fv.cell_faces.begin() + fv.cell_face_offsets[static_cast<std::size_t>(c)],
              fv.cell_faces.begin() + fv.cell_face_offsets[static_cast<std::size_t>(c) + 1],
              [](index_t a, index_t b) { return (a < 0 ? ~a : a) < (b < 0 ? ~b : b); });

  // 9. Closure check: Σ ±S_f ≈ 0 for every cell (a cell face not matched would break it).
  for (index_t c = 0; c < n_cells; ++c) {
    Vec3 sum = Vec3::Zero();
    double mag = 0.0;
    for (index_t e = fv.cell_face_offsets[static_cast<std::size_t>(c)]; e < fv.cell_face_offsets[static_cast<std::size_t>(c) + 1]; ++e) {
      const index_t ef = fv.cell_faces[static_cast<std::size_t>(e)];
      const std::size_t f = static_cast<std::size_t>(FvMesh::face_of(ef));
      const Vec3 s(fv.sx[f], fv.sy[f], fv.sz[f]);
      sum += ef < 0 ? Vec3(-s) : s;
      mag += s.norm();
    }
    if (sum.norm() > 1e-9 * mag)
      throw CheckError("solver mesh: cell " + std::to_string(fv.cell_from_mesh[static_cast<std::size_t>(c)]) +
                       " is not closed (|Σ S_f| / Σ|S_f| = " + std::to_string(sum.norm() / mag) + ")");
  }
  return fv;
}

}  // namespace dynstab::solver
