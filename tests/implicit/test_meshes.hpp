// Small meshes for the fast-path tests, built in memory: a structured O-grid around a body
// of revolution (optionally with cruciform fins cut out of it) and a warped box.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "dynstab/mesh.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::implicit::testing {

using Eigen::Vector3d;
using mesh::PatchKind;

/// A structured ni × nj × nk block (periodic in k when `periodic_k`) with nodes at
/// position(i, j, k), keeping the cells where keep(i, j, k). Each side s (i = 0, i = ni,
/// j = 0, j = nj, k = 0, k = nk) becomes patch side_family[s] of side_kind[s]; the faces
/// between a kept and a removed cell become the wall patch `cut_family`.
struct Block {
  int ni = 1, nj = 1, nk = 1;
  bool periodic_k = false;
  std::function<Vector3d(int, int, int)> position;
  std::function<bool(int, int, int)> keep = [](int, int, int) { return true; };
  std::array<std::string, 6> side_family;
  std::array<PatchKind, 6> side_kind{PatchKind::farfield, PatchKind::farfield, PatchKind::farfield,
                                     PatchKind::farfield, PatchKind::farfield, PatchKind::farfield};
  std::string cut_family = "fins";
};

inline mesh::UnstructuredMesh block_mesh(const Block& b) {
  mesh::UnstructuredMesh m;
  const int nk_nodes = b.periodic_k ? b.nk : b.nk + 1;
  auto node = [&](int i, int j, int k) {
    if (b.periodic_k) k = ((k % b.nk) + b.nk) % b.nk;
    return static_cast<mesh::index_t>((k * (b.nj + 1) + j) * (b.ni + 1) + i);
  };
  for (int k = 0; k < nk_nodes; ++k)
    for (int j = 0; j <= b.nj; ++j)
      for (int i = 0; i <= b.ni; ++i) {
        const Vector3d p = b.position(i, j, k);
        m.x.push_back(p.x());
        m.y.push_back(p.y());
        m.z.push_back(p.z());
      }
  auto pos = [&](mesh::index_t n) { return Vector3d(m.x[n], m.y[n], m.z[n]); };
  auto kept = [&](int i, int j, int k) {
    if (b.periodic_k) k = ((k % b.nk) + b.nk) % b.nk;
    return i >= 0 && i < b.ni && j >= 0 && j < b.nj && k >= 0 && k < b.nk && b.keep(i, j, k);
  };
  for (int k = 0; k < b.nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        if (!b.keep(i, j, k)) continue;
        std::array<mesh::index_t, 8> c = {node(i, j, k),         node(i + 1, j, k),     node(i + 1, j + 1, k),
                                          node(i, j + 1, k),     node(i, j, k + 1),     node(i + 1, j, k + 1),
                                          node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        const double vol = (pos(c[1]) - pos(c[0])).cross(pos(c[3]) - pos(c[0])).dot(pos(c[4]) - pos(c[0]));
        if (vol < 0)
          for (int q = 0; q < 4; ++q) std::swap(c[static_cast<std::size_t>(q)], c[static_cast<std::size_t>(q + 4)]);
        m.cell_nodes.insert(m.cell_nodes.end(), c.begin(), c.end());
        m.cell_offsets.push_back(static_cast<mesh::index_t>(m.cell_nodes.size()));
      }
  // Boundary faces, each oriented away from its cell's centre.
  std::map<std::string, std::size_t> patch_of;
  auto add = [&](const std::string& fam, PatchKind kind, std::array<mesh::index_t, 4> f, const Vector3d& centre) {
    auto it = patch_of.find(fam);
    if (it == patch_of.end()) {
      it = patch_of.emplace(fam, m.patches.size()).first;
      mesh::Patch p;
      p.family = fam;
      p.kind = kind;
      m.patches.push_back(p);
    }
    const Vector3d a = pos(f[2]) - pos(f[0]), d = pos(f[3]) - pos(f[1]);
    const Vector3d fc = 0.25 * (pos(f[0]) + pos(f[1]) + pos(f[2]) + pos(f[3]));
    if (a.cross(d).dot(fc - centre) < 0) std::swap(f[1], f[3]);
    mesh::Patch& p = m.patches[it->second];
    p.face_nodes.insert(p.face_nodes.end(), f.begin(), f.end());
    p.face_offsets.push_back(static_cast<mesh::index_t>(p.face_nodes.size()));
  };
  for (int k = 0; k < b.nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        if (!b.keep(i, j, k)) continue;
        Vector3d centre = Vector3d::Zero();
        for (int d = 0; d < 8; ++d) centre += pos(node(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1)));
        centre /= 8.0;
        // Six faces: (axis, side), the neighbour's indices and the four nodes.
        const std::array<std::array<int, 3>, 6> nb = {{{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                                       {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}}};
        const std::array<std::array<mesh::index_t, 4>, 6> fn = {{
            {node(i, j, k), node(i, j + 1, k), node(i, j + 1, k + 1), node(i, j, k + 1)},
            {node(i + 1, j, k), node(i + 1, j + 1, k), node(i + 1, j + 1, k + 1), node(i + 1, j, k + 1)},
            {node(i, j, k), node(i + 1, j, k), node(i + 1, j, k + 1), node(i, j, k + 1)},
            {node(i, j + 1, k), node(i + 1, j + 1, k), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)},
            {node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k)},
            {node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)},
        }};
        for (int s = 0; s < 6; ++s) {
          const auto& q = nb[static_cast<std::size_t>(s)];
          const bool outside = q[0] < 0 || q[0] >= b.ni || q[1] < 0 || q[1] >= b.nj ||
                               (!b.periodic_k && (q[2] < 0 || q[2] >= b.nk));
          if (outside) {
            const auto& fam = b.side_family[static_cast<std::size_t>(s)];
            if (!fam.empty()) add(fam, b.side_kind[static_cast<std::size_t>(s)], fn[static_cast<std::size_t>(s)], centre);
          } else if (!kept(q[0], q[1], q[2])) {
            add(b.cut_family, PatchKind::wall, fn[static_cast<std::size_t>(s)], centre);
          }
        }
      }
  return m;
}

/// The O-grid around r = 0.5 + bump·sin²(πx/length) for x in [0, length] (wall "body"),
/// out to r_out ("farfield"), inflow plane x = 0 ("farfield"), outlet x = length
/// ("outlet"); radial spacing stretched by `stretch`; θ from the +y axis towards +z.
/// With fins: four fins of `fin_cells` θ-cells each, centred on θ = 0°, 90°, 180°, 270°
/// (a "+" set: ±y, ±z), removed from the mesh for the last `fin_chord_cells` i-cells and
/// the first `fin_span_cells` j-cells (patch "fins").
struct BodySpec {
  int n_x = 16, n_r = 8, n_theta = 16;
  double length = 3.0, r_out = 2.5, stretch = 1.2, bump = 0.08;
  bool fins = false;
  int fin_chord_cells = 4, fin_span_cells = 3;
  double fin_half_angle = 0.06;  // half-width of each fin's θ-cell, rad
};

inline mesh::UnstructuredMesh body_mesh(const BodySpec& s) {
  const double pi = std::numbers::pi;
  std::vector<double> rs(static_cast<std::size_t>(s.n_r) + 1, 0.0);
  for (int j = 1; j <= s.n_r; ++j) rs[static_cast<std::size_t>(j)] = rs[static_cast<std::size_t>(j - 1)] + std::pow(s.stretch, j - 1);
  for (double& v : rs) v /= rs.back();
  // θ nodes: uniform, or with each fin a thin cell [θ_f − δ, θ_f + δ] and the four
  // quadrants between them cut uniformly.
  std::vector<double> th(static_cast<std::size_t>(s.n_theta), 0.0);
  if (!s.fins) {
    for (int k = 0; k < s.n_theta; ++k) th[static_cast<std::size_t>(k)] = 2.0 * pi * k / s.n_theta;
  } else {
    const int per = s.n_theta / 4;  // cells per quadrant, the first the fin
    for (int q = 0; q < 4; ++q)
      for (int k = 0; k < per; ++k) {
        const double base = q * pi / 2 - s.fin_half_angle;
        const double t = k == 0 ? 0.0 : 2 * s.fin_half_angle + (pi / 2 - 2 * s.fin_half_angle) * (k - 1) / (per - 1);
        th[static_cast<std::size_t>(q * per + k)] = base + t;
      }
  }
  Block b;
  b.ni = s.n_x, b.nj = s.n_r, b.nk = s.n_theta;
  b.periodic_k = true;
  b.position = [=](int i, int j, int k) {
    const double x = s.length * i / s.n_x;
    const double r_wall = 0.5 + s.bump * std::pow(std::sin(pi * x / s.length), 2);
    const double r = r_wall + (s.r_out - r_wall) * rs[static_cast<std::size_t>(j)];
    const double t = th[static_cast<std::size_t>(((k % s.n_theta) + s.n_theta) % s.n_theta)];
    return Vector3d(x, r * std::cos(t), r * std::sin(t));
  };
  if (s.fins) {
    const int per = s.n_theta / 4;
    b.keep = [=](int i, int j, int k) {
      return !(k % per == 0 && i >= s.n_x - s.fin_chord_cells && j < s.fin_span_cells);
    };
  }
  b.side_family = {"farfield", "outlet", "body", "farfield", "", ""};
  b.side_kind = {PatchKind::farfield, PatchKind::outlet, PatchKind::wall, PatchKind::farfield, PatchKind::farfield,
                 PatchKind::farfield};
  return block_mesh(b);
}

/// A box [−h, h]³ of n³ cells with interior nodes moved by a smooth warp of relative size
/// `warp`; every side one patch (`family`, `kind`).
inline mesh::UnstructuredMesh warped_box(int n, double h, double warp, PatchKind kind, const std::string& family) {
  Block b;
  b.ni = b.nj = b.nk = n;
  const double d = 2.0 * h / n;
  b.position = [=](int i, int j, int k) {
    Vector3d p(-h + i * d, -h + j * d, -h + k * d);
    if (i > 0 && i < n && j > 0 && j < n && k > 0 && k < n) {
      const double pi = std::numbers::pi;
      const double a = p.x() / h, bb = p.y() / h, c = p.z() / h;
      p += warp * d * Vector3d(std::sin(pi * bb + 0.3) * std::cos(pi * c), std::sin(pi * c + 0.7) * std::cos(pi * a),
                               std::sin(pi * a + 1.1) * std::cos(pi * bb));
    }
    return p;
  };
  b.side_family = {family, family, family, family, family, family};
  b.side_kind = {kind, kind, kind, kind, kind, kind};
  return block_mesh(b);
}

/// Largest |u − ref| over every conservative variable and cell.
inline double max_deviation(const solver::State& u, const solver::State& ref) {
  double d = 0;
  for (int v = 0; v < solver::State::n_vars; ++v)
    for (std::size_t i = 0; i < u.rho.size(); ++i) d = std::max(d, std::abs((*u.vars()[v])[i] - (*ref.vars()[v])[i]));
  return d;
}

}  // namespace dynstab::implicit::testing
