// The revolved CH-topology mesh (see mesher.hpp): meridional grid × azimuthal lines, fin
// cells removed, wall nodes moved onto the fin's leading-edge circle and flat tip, cells
// and boundary patches in the unstructured contract of mesh.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>

#include "azimuthal.hpp"
#include "dynstab/mesh_metrics.hpp"
#include "dynstab/mesher.hpp"
#include "meridional.hpp"

namespace dynstab::mesher {

using mesh::index_t;
using detail::EdgeTag;

namespace {

constexpr double pi = std::numbers::pi;

struct V3 {
  double x, y, z;
};
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

}  // namespace

std::string MeshBuild::label(index_t c) const {
  const auto u = static_cast<std::size_t>(c);
  return std::string("block ") + block_name(cell_block[u]) + ", i=" + std::to_string(cell_i[u]) +
         " j=" + std::to_string(cell_j[u]) + " k=" + std::to_string(cell_k[u]);
}

double domain_volume(const MeshConfig& c) {
  const double R = c.farfield_radius;
  return 2.0 / 3.0 * pi * R * R * R + pi * R * R * c.downstream_length;
}

std::vector<std::pair<std::string, double>> patch_areas(const mesh::UnstructuredMesh& m) {
  std::vector<std::pair<std::string, double>> out;
  for (const mesh::Patch& p : m.patches) {
    double a = 0.0;
    for (index_t f = 0; f < p.n_faces(); ++f) {
      const auto b = static_cast<std::size_t>(p.face_offsets[static_cast<std::size_t>(f)]);
      const auto e = static_cast<std::size_t>(p.face_offsets[static_cast<std::size_t>(f) + 1]);
      a += mesh::face_metrics(m, std::span<const index_t>(p.face_nodes.data() + b, e - b)).mag_area;
    }
    out.emplace_back(p.family, a);
  }
  return out;
}

MeshBuild build_mesh(const geometry::GeometryConfig& gconf, const MeshConfig& cfg) {
  gconf.validate("geometry");
  cfg.validate("mesh", gconf);
  const geometry::Shape shape(gconf);
  const detail::Design design = detail::make_design(shape, cfg);
  const detail::MeridionalGrid mg = detail::build_meridional(shape, design, cfg.level);
  const detail::Azimuthal az = detail::make_azimuthal(shape, cfg, design, cfg.level);
  const int NK = az.n_total;
  const int n2 = mg.n_nodes();
  const bool fins = az.n_fins > 0;

  MeshBuild out;
  out.blocks = mg.blocks;
  out.n_azimuthal = NK;
  out.n_fin_gap = az.n_gap;
  out.max_line_growth = std::max(mg.max_growth, az.max_sector_growth());

  // 1. 3-D node numbering: one node per axis point, NK per other meridional node.
  std::vector<index_t> first(static_cast<std::size_t>(n2) + 1, 0);
  for (int p = 0; p < n2; ++p) {
    const std::int64_t next = first[static_cast<std::size_t>(p)] + (mg.r[static_cast<std::size_t>(p)] == 0.0 ? 1 : NK);
    if (next > 2000000000) throw InputError("mesh.level = " + std::to_string(cfg.level) + ": too many nodes for 32-bit CGNS indices");
    first[static_cast<std::size_t>(p) + 1] = static_cast<index_t>(next);
  }
  const index_t n3 = first.back();
  auto on_axis = [&](int p) { return mg.r[static_cast<std::size_t>(p)] == 0.0; };
  auto node3 = [&](int p, int k) -> index_t {
    if (on_axis(p)) return first[static_cast<std::size_t>(p)];
    return first[static_cast<std::size_t>(p)] + ((k % NK) + NK) % NK;
  };

  // 2. Node positions: revolve, then put the fin's leading-edge and tip nodes on the B-rep.
  std::vector<double> X(static_cast<std::size_t>(n3)), Y(X.size()), Z(X.size());
  // Ahead of the leading-edge station (and above the tip) the displacement fades out within
  // two leading-edge radii; a cell there is compressed by at most half.
  const double le_blend = fins ? std::min(2.0 * az.le_radius, 0.5 * (az.x_front - design.x_junction)) : 0.0;
#pragma omp parallel
  {
    std::vector<double> theta(static_cast<std::size_t>(NK));
#pragma omp for schedule(static)
    for (int p = 0; p < n2; ++p) {
      const double x = mg.x[static_cast<std::size_t>(p)], r = mg.r[static_cast<std::size_t>(p)];
      const auto i0 = static_cast<std::size_t>(first[static_cast<std::size_t>(p)]);
      if (r == 0.0) {
        X[i0] = x;
        Y[i0] = 0.0;
        Z[i0] = 0.0;
        continue;
      }
      az.angles(x, r, theta.data());
      const bool tip_row = fins && r == az.r_tip && x >= az.x_front && x <= az.x_te;
      const bool le_zone = fins && x <= az.x_front && x >= az.x_front - le_blend && r >= az.r_body &&
                           r <= az.r_tip + le_blend;
      for (int k = 0; k < NK; ++k) {
        const double th = theta[static_cast<std::size_t>(k)];
        double px = x, py = r * std::sin(th), pz = r * std::cos(th);
        int l = 0;
        const int m = (tip_row || le_zone) ? az.gap_fin(k, l) : -1;
        if (m >= 0) {
          const double phi = az.phi[static_cast<std::size_t>(m)];
          if (tip_row) {  // flat tip ζ = r_tip, on the wedge line η = s_l h(x)
            const double eta = az.s_gap[static_cast<std::size_t>(l)] * az.h(x);
            py = az.r_tip * std::sin(phi) + eta * std::cos(phi);
            pz = az.r_tip * std::cos(phi) - eta * std::sin(phi);
          }
          if (le_zone && l > 0 && l < az.n_gap) {  // onto the leading-edge circle, blended ahead of it
            const double dxl = az.le_radius * (std::sin(az.wedge_half_angle) - std::cos(az.omega[static_cast<std::size_t>(l)]));
            const double wx = std::clamp(1.0 - (az.x_front - x) / le_blend, 0.0, 1.0);
            const double wr = r <= az.r_tip ? 1.0 : std::clamp(1.0 - (r - az.r_tip) / le_blend, 0.0, 1.0);
            px = x + dxl * wx * wr;
          }
        }
        X[i0 + static_cast<std::size_t>(k)] = px;
        Y[i0 + static_cast<std::size_t>(k)] = py;
        Z[i0 + static_cast<std::size_t>(k)] = pz;
      }
    }
  }

  // 3. Cells: hexes (then prisms where a quad touches the axis); none inside the fins.
  const int nq = mg.n_quads();
  std::vector<int> axis_edge(static_cast<std::size_t>(nq), -1);
  for (int q = 0; q < nq; ++q)
    for (int e = 0; e < 4; ++e)
      if (on_axis(mg.quad[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)]) &&
          on_axis(mg.quad[static_cast<std::size_t>(q)][static_cast<std::size_t>((e + 1) % 4)]))
        axis_edge[static_cast<std::size_t>(q)] = e;
  auto removed = [&](int q, int k) {
    int fin = 0;
    return mg.quad_in_fin_box[static_cast<std::size_t>(q)] && az.cell_in_gap(k, fin);
  };
  auto pos = [&](index_t n) { return V3{X[static_cast<std::size_t>(n)], Y[static_cast<std::size_t>(n)], Z[static_cast<std::size_t>(n)]}; };
  mesh::UnstructuredMesh& m = out.mesh;
  struct CellRef {
    int q, k;
  };
  std::vector<CellRef> refs;
  refs.reserve(static_cast<std::size_t>(nq) * static_cast<std::size_t>(NK));
  for (int pass = 0; pass < 2; ++pass)
    for (int q = 0; q < nq; ++q) {
      if ((axis_edge[static_cast<std::size_t>(q)] >= 0) != (pass == 1)) continue;
      for (int k = 0; k < NK; ++k)
        if (!removed(q, k)) refs.push_back({q, k});
    }
  const auto n_cells = refs.size();
  m.cell_offsets.assign(n_cells + 1, 0);
  out.cell_block.resize(n_cells);
  out.cell_i.resize(n_cells);
  out.cell_j.resize(n_cells);
  out.cell_k.resize(n_cells);
  for (std::size_t c = 0; c < n_cells; ++c) {
    const int q = refs[c].q;
    m.cell_offsets[c + 1] = m.cell_offsets[c] + (axis_edge[static_cast<std::size_t>(q)] >= 0 ? 6 : 8);
    out.cell_block[c] = mg.quad_block[static_cast<std::size_t>(q)];
    out.cell_i[c] = mg.quad_i[static_cast<std::size_t>(q)];
    out.cell_j[c] = mg.quad_j[static_cast<std::size_t>(q)];
    out.cell_k[c] = refs[c].k;
  }
  m.cell_nodes.resize(static_cast<std::size_t>(m.cell_offsets.back()));
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < n_cells; ++c) {
    const int q = refs[c].q, k = refs[c].k;
    const auto& Q = mg.quad[static_cast<std::size_t>(q)];
    index_t* cn = m.cell_nodes.data() + m.cell_offsets[c];
    const int e = axis_edge[static_cast<std::size_t>(q)];
    if (e < 0) {
      // Bottom face at θ_{k+1}, top at θ_k: (e_x, e_r, −e_θ) is right-handed.
      for (int v = 0; v < 4; ++v) {
        cn[v] = node3(Q[static_cast<std::size_t>(v)], k + 1);
        cn[v + 4] = node3(Q[static_cast<std::size_t>(v)], k);
      }
    } else {
      // Axis edge (a, b); d next to a, c next to b: triangles (a, d_k, d_k+1), (b, c_k, c_k+1).
      const int a = Q[static_cast<std::size_t>(e)], b = Q[static_cast<std::size_t>((e + 1) % 4)];
      const int cc = Q[static_cast<std::size_t>((e + 2) % 4)], d = Q[static_cast<std::size_t>((e + 3) % 4)];
      index_t p[6] = {node3(a, k), node3(d, k), node3(d, k + 1), node3(b, k), node3(cc, k), node3(cc, k + 1)};
      const V3 p0 = pos(p[0]), p1 = pos(p[1]), p2 = pos(p[2]), p3 = pos(p[3]);
      if (dot(cross(sub(p1, p0), sub(p2, p0)), sub(p3, p0)) < 0) {
        std::swap(p[1], p[2]);
        std::swap(p[4], p[5]);
      }
      std::copy(p, p + 6, cn);
    }
  }

  // 4. Boundary faces, patch by patch: revolved boundary edges and the faces of the removed
  // fin cells. Each is oriented out of its cell (away from the cell's node centroid).
  const int n_fins = az.n_fins;
  const int p_fin0 = 3, p_far = 3 + n_fins, p_out = 4 + n_fins;
  m.patches.resize(static_cast<std::size_t>(5 + n_fins));
  m.patches[0].family = std::string(mesh::family_nose);
  m.patches[1].family = std::string(mesh::family_body);
  m.patches[2].family = std::string(mesh::family_base);
  for (int f = 0; f < n_fins; ++f) m.patches[static_cast<std::size_t>(p_fin0 + f)].family = mesh::family_fin(f + 1);
  m.patches[static_cast<std::size_t>(p_far)].family = std::string(mesh::family_farfield);
  m.patches[static_cast<std::size_t>(p_far)].kind = mesh::PatchKind::farfield;
  m.patches[static_cast<std::size_t>(p_out)].family = std::string(mesh::family_outlet);
  m.patches[static_cast<std::size_t>(p_out)].kind = mesh::PatchKind::outlet;

  // Neighbour quad across each meridional edge.
  std::vector<std::array<int, 4>> nbr(static_cast<std::size_t>(nq), {-1, -1, -1, -1});
  {
    std::unordered_map<std::uint64_t, std::pair<int, int>> seen;
    seen.reserve(static_cast<std::size_t>(nq) * 2);
    for (int q = 0; q < nq; ++q)
      for (int e = 0; e < 4; ++e) {
        const auto& Q = mg.quad[static_cast<std::size_t>(q)];
        const auto u = static_cast<std::uint64_t>(Q[static_cast<std::size_t>(e)]);
        const auto v = static_cast<std::uint64_t>(Q[static_cast<std::size_t>((e + 1) % 4)]);
        const std::uint64_t key = std::min(u, v) << 32 | std::max(u, v);
        auto [it, fresh] = seen.try_emplace(key, q, e);
        if (!fresh) {
          nbr[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)] = it->second.first;
          nbr[static_cast<std::size_t>(it->second.first)][static_cast<std::size_t>(it->second.second)] = q;
        }
      }
  }
  auto add_face = [&](int patch, std::size_t cell, std::vector<index_t> nodes) {
    // Drop the repeated axis node of a face with an axis edge (a triangle).
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    if (nodes.size() > 1 && nodes.front() == nodes.back()) nodes.pop_back();
    V3 fc{0, 0, 0}, cc{0, 0, 0}, nrm{0, 0, 0};
    for (index_t n : nodes) {
      const V3 p = pos(n);
      fc = {fc.x + p.x, fc.y + p.y, fc.z + p.z};
    }
    const double inv = 1.0 / static_cast<double>(nodes.size());
    fc = {fc.x * inv, fc.y * inv, fc.z * inv};
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      const V3 c1 = cross(sub(pos(nodes[a]), fc), sub(pos(nodes[(a + 1) % nodes.size()]), fc));
      nrm = {nrm.x + c1.x, nrm.y + c1.y, nrm.z + c1.z};
    }
    const index_t b = m.cell_offsets[cell], e = m.cell_offsets[cell + 1];
    for (index_t a = b; a < e; ++a) {
      const V3 p = pos(m.cell_nodes[static_cast<std::size_t>(a)]);
      cc = {cc.x + p.x, cc.y + p.y, cc.z + p.z};
    }
    const double ic = 1.0 / (e - b);
    cc = {cc.x * ic, cc.y * ic, cc.z * ic};
    if (dot(nrm, sub(fc, cc)) < 0) std::reverse(nodes.begin(), nodes.end());
    mesh::Patch& P = m.patches[static_cast<std::size_t>(patch)];
    P.face_nodes.insert(P.face_nodes.end(), nodes.begin(), nodes.end());
    P.face_offsets.push_back(static_cast<index_t>(P.face_nodes.size()));
  };
  for (std::size_t c = 0; c < n_cells; ++c) {
    const int q = refs[c].q, k = refs[c].k;
    const auto& Q = mg.quad[static_cast<std::size_t>(q)];
    for (int e = 0; e < 4; ++e) {
      const int u = Q[static_cast<std::size_t>(e)], v = Q[static_cast<std::size_t>((e + 1) % 4)];
      if (on_axis(u) && on_axis(v)) continue;
      const EdgeTag tag = mg.quad_edge[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)];
      int patch = -1;
      switch (tag) {
        case EdgeTag::nose: patch = 0; break;
        case EdgeTag::body: patch = 1; break;
        case EdgeTag::base: patch = 2; break;
        case EdgeTag::farfield: patch = p_far; break;
        case EdgeTag::outlet: patch = p_out; break;
        case EdgeTag::axis: break;
        case EdgeTag::interior: {
          const int qn = nbr[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)];
          int fin = 0;
          if (qn >= 0 && mg.quad_in_fin_box[static_cast<std::size_t>(qn)] && az.cell_in_gap(k, fin)) patch = p_fin0 + fin;
          break;
        }
      }
      if (patch >= 0) add_face(patch, c, {node3(u, k), node3(v, k), node3(v, k + 1), node3(u, k + 1)});
    }
    if (mg.quad_in_fin_box[static_cast<std::size_t>(q)]) {
      int fin = 0;
      for (int side : {0, 1}) {
        const int kn = side == 0 ? k - 1 : k + 1;
        if (!az.cell_in_gap(kn, fin)) continue;
        const int level = side == 0 ? k : k + 1;
        add_face(p_fin0 + fin, c,
                 {node3(Q[0], level), node3(Q[1], level), node3(Q[2], level), node3(Q[3], level)});
      }
    }
  }

  // 5. Drop the nodes inside the fins (no cell uses them) and renumber.
  std::vector<index_t> renum(static_cast<std::size_t>(n3), -1);
  for (index_t n : m.cell_nodes) renum[static_cast<std::size_t>(n)] = 0;
  index_t used = 0;
  for (auto& v : renum)
    if (v == 0) v = used++;
  m.x.resize(static_cast<std::size_t>(used));
  m.y.resize(m.x.size());
  m.z.resize(m.x.size());
  out.node_k.assign(m.x.size(), -1);
  for (int p = 0; p < n2; ++p) {
    if (on_axis(p)) continue;
    for (int k = 0; k < NK; ++k) {
      const index_t t = renum[static_cast<std::size_t>(first[static_cast<std::size_t>(p)] + k)];
      if (t >= 0) out.node_k[static_cast<std::size_t>(t)] = k;
    }
  }
  for (index_t n = 0; n < n3; ++n) {
    const index_t t = renum[static_cast<std::size_t>(n)];
    if (t < 0) continue;
    m.x[static_cast<std::size_t>(t)] = X[static_cast<std::size_t>(n)];
    m.y[static_cast<std::size_t>(t)] = Y[static_cast<std::size_t>(n)];
    m.z[static_cast<std::size_t>(t)] = Z[static_cast<std::size_t>(n)];
  }
  for (index_t& n : m.cell_nodes) n = renum[static_cast<std::size_t>(n)];
  for (mesh::Patch& P : m.patches)
    for (index_t& n : P.face_nodes) n = renum[static_cast<std::size_t>(n)];
  return out;
}

}  // namespace dynstab::mesher
