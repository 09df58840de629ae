// Face list and metrics of the finite-volume mesh (see dynstab/solver/fv_mesh.hpp).
#include "dynstab/solver/fv_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesh_partition.hpp"

namespace dynstab::solver {

namespace {

using mesh::Vec3;

/// Node positions of local face k of input cell c, in the cell's outward order.
int gather_face(const mesh::UnstructuredMesh& m, index_t c, int k, std::array<Vec3, 4>& p) {
  const index_t* cn = m.cell_nodes.data() + m.cell_offsets[c];
  const mesh::LocalFace& lf = mesh::local_faces(m.cell_size(c))[static_cast<std::size_t>(k)];
  for (int i = 0; i < lf.n_nodes; ++i)
    p[static_cast<std::size_t>(i)] = mesh::node_position(m, cn[lf.nodes[static_cast<std::size_t>(i)]]);
  return lf.n_nodes;
}

/// Reverse Cuthill–McKee order of the cell graph: new_of_old. Each cell's neighbours are
/// visited by ascending degree, then index.
std::vector<index_t> rcm_order(const mesh::CellGraph& graph) {
  const index_t n = graph.n_cells();
  const std::vector<index_t>& off = graph.offsets;
  std::vector<index_t> deg(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i) deg[static_cast<std::size_t>(i)] = off[static_cast<std::size_t>(i) + 1] - off[static_cast<std::size_t>(i)];
  std::vector<index_t> adj = graph.neighbours;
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

  // 1. Face topology of the mesh library: cell faces paired, patch faces matched and checked.
  mesh::MeshFaces mf;
  try {
    mf = mesh::build_faces(m);
  } catch (const CheckError& e) {
    throw CheckError(std::string("solver mesh: ") + e.what());
  }
  const index_t n_internal = mf.n_internal();

  // 2. Cell order.
  FvMesh fv;
  fv.n_cells = n_cells;
  std::vector<index_t> new_of_old(static_cast<std::size_t>(n_cells));
  if (ordering == CellOrdering::reverse_cuthill_mckee)
    new_of_old = rcm_order(mesh::cell_graph(n_cells, mf.owner, mf.neighbour));
  else
    std::iota(new_of_old.begin(), new_of_old.end(), 0);
  fv.cell_from_mesh.resize(static_cast<std::size_t>(n_cells));
  for (index_t c = 0; c < n_cells; ++c) fv.cell_from_mesh[static_cast<std::size_t>(new_of_old[static_cast<std::size_t>(c)])] = c;

  // 3. Face list: interior faces sorted by (owner, neighbour) in the new numbering, then the
  //    patches in order. Each face takes its node order from the cell that owns it now, as
  //    that cell lists it (input cell and local face).
  struct Face {
    index_t owner, neighbour;
    index_t cell;  // input numbering
    int local;
  };
  std::vector<Face> faces(static_cast<std::size_t>(mf.n_faces()));
  for (index_t f = 0; f < n_internal; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const index_t a = mf.owner[i], b = mf.neighbour[i];
    const index_t na = new_of_old[static_cast<std::size_t>(a)], nb = new_of_old[static_cast<std::size_t>(b)];
    faces[i] = na < nb ? Face{na, nb, a, mf.owner_local_face[i]}
                       : Face{nb, na, b, mf.neighbour_local_face[i]};
  }
  if (ordering != CellOrdering::as_given)  // as given, build_faces' order is already this one
    std::sort(faces.begin(), faces.begin() + n_internal, [](const Face& x, const Face& y) {
      return x.owner != y.owner ? x.owner < y.owner : x.neighbour < y.neighbour;
    });
  for (std::size_t i = static_cast<std::size_t>(n_internal); i < faces.size(); ++i) {
    const index_t c = mf.owner[i];
    faces[i] = {new_of_old[static_cast<std::size_t>(c)], -1, c, mf.owner_local_face[i]};
  }
  fv.n_interior_faces = n_internal;
  fv.n_faces = mf.n_faces();
  for (std::size_t p = 0; p < m.patches.size(); ++p)
    fv.patches.push_back({m.patches[p].family, m.patches[p].kind, n_internal + mf.patch_start[p],
                          n_internal + mf.patch_start[p + 1]});
  mf = {};

  // 4. Face geometry, from the owner's outward node order.
  const std::size_t nf = faces.size(), ni = static_cast<std::size_t>(fv.n_interior_faces);
  fv.owner.resize(nf);
  fv.neighbour.resize(ni);
  for (auto* v : {&fv.sx, &fv.sy, &fv.sz, &fv.gx, &fv.gy, &fv.gz}) v->resize(nf);
  for (auto* v : {&fv.bcx, &fv.bcy, &fv.bcz}) v->resize(nf - ni);
  std::vector<double> fcx(nf), fcy(nf), fcz(nf);
  parallel_for(static_cast<index_t>(nf), [&](index_t f) {
    const Face& face = faces[static_cast<std::size_t>(f)];
    std::array<Vec3, 4> p;
    const int n = gather_face(m, face.cell, face.local, p);
    Vec3 s = Vec3::Zero(), g = Vec3::Zero(), xa = Vec3::Zero();
    double a_sum = 0.0;
    mesh::for_each_triangle(p.data(), n, [&](const mesh::FaceTriangle& t) {
      const Vec3 st = t.area();
      const Vec3 xt = t.centroid();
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

  // 5. Cell volumes and centroids: tetrahedra from the cell's node mean to every face
  //    triangle (cell's own outward order).
  fv.volume.resize(static_cast<std::size_t>(n_cells));
  for (auto* v : {&fv.cx, &fv.cy, &fv.cz}) v->resize(static_cast<std::size_t>(n_cells));
  parallel_for(n_cells, [&](index_t c_new) {
    const index_t c = fv.cell_from_mesh[static_cast<std::size_t>(c_new)];
    const index_t sz = m.cell_size(c);
    Vec3 ref = Vec3::Zero();
    for (index_t i = 0; i < sz; ++i)
      ref += mesh::node_position(m, m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c] + i)]);
    ref /= sz;
    double vol = 0.0;
    Vec3 moment = Vec3::Zero();
    std::array<Vec3, 4> p;
    for (int k = 0; k < static_cast<int>(mesh::local_faces(sz).size()); ++k) {
      const int n = gather_face(m, c, k, p);
      mesh::for_each_triangle(p.data(), n, [&](const mesh::FaceTriangle& t) {
        const double v = (t.a - ref).dot((t.b - ref).cross(t.c - ref)) / 6.0;
        vol += v;
        moment += v * (ref + t.a + t.b + t.c) / 4.0;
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

  // 6. Interpolation weights (OpenFOAM's surfaceInterpolation::makeWeights).
  fv.weight.resize(ni);
  parallel_for(fv.n_interior_faces, [&](index_t f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const std::size_t o = static_cast<std::size_t>(fv.owner[i]), nb = static_cast<std::size_t>(fv.neighbour[i]);
    const double d_own = fv.sx[i] * (fcx[i] - fv.cx[o]) + fv.sy[i] * (fcy[i] - fv.cy[o]) + fv.sz[i] * (fcz[i] - fv.cz[o]);
    const double d_nei = fv.sx[i] * (fv.cx[nb] - fcx[i]) + fv.sy[i] * (fv.cy[nb] - fcy[i]) + fv.sz[i] * (fv.cz[nb] - fcz[i]);
    const double sum = d_own + d_nei;
    fv.weight[i] = std::abs(sum) > 0.0 ? std::clamp(d_nei / sum, 0.0, 1.0) : 0.5;
  });

  // 7. Cell → face CSR (ascending face index per cell; ~f marks the neighbour side).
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

  // 8. Closure check: Σ ±S_f ≈ 0 for every cell (a cell face not matched would break it).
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
