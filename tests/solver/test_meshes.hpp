// Small meshes built in memory for the solver tests: mapped boxes of hexes (optionally with
// prisms), with one patch per side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "dynstab/mesh.hpp"

namespace dynstab::solver::testing {

using mesh::PatchKind;
using mesh::UnstructuredMesh;

/// A box of nx × ny × nz cells; node (i, j, k) sits at map(i/nx, j/ny, k/nz). Patches in
/// the order xmin, xmax, ymin, ymax, zmin, zmax with the given kinds. With `prisms`, the
/// cells with (i + j) odd are split into two PENTA_6 along their z-edges.
struct BoxSpec {
  int nx = 4, ny = 4, nz = 4;
  std::function<Eigen::Vector3d(double, double, double)> map = [](double a, double b, double c) {
    return Eigen::Vector3d(a, b, c);
  };
  std::array<PatchKind, 6> kinds{PatchKind::farfield, PatchKind::farfield, PatchKind::farfield,
                                 PatchKind::farfield, PatchKind::farfield, PatchKind::farfield};
  bool prisms = false;
};

inline UnstructuredMesh box_mesh(const BoxSpec& s) {
  UnstructuredMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<mesh::index_t>(i + (s.nx + 1) * (j + (s.ny + 1) * k)); };
  for (int k = 0; k <= s.nz; ++k)
    for (int j = 0; j <= s.ny; ++j)
      for (int i = 0; i <= s.nx; ++i) {
        const Eigen::Vector3d p = s.map(double(i) / s.nx, double(j) / s.ny, double(k) / s.nz);
        m.x.push_back(p.x());
        m.y.push_back(p.y());
        m.z.push_back(p.z());
      }
  auto split = [&](int i, int j) { return s.prisms && ((i + j) % 2 == 1); };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const std::array<mesh::index_t, 8> h = {id(i, j, k),         id(i + 1, j, k),     id(i + 1, j + 1, k),
                                                id(i, j + 1, k),     id(i, j, k + 1),     id(i + 1, j, k + 1),
                                                id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        if (split(i, j)) {
          for (auto tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
            for (int t : tri) m.cell_nodes.push_back(h[static_cast<std::size_t>(t)]);
            for (int t : tri) m.cell_nodes.push_back(h[static_cast<std::size_t>(t + 4)]);
            m.cell_offsets.push_back(static_cast<mesh::index_t>(m.cell_nodes.size()));
          }
        } else {
          m.cell_nodes.insert(m.cell_nodes.end(), h.begin(), h.end());
          m.cell_offsets.push_back(static_cast<mesh::index_t>(m.cell_nodes.size()));
        }
      }
  const std::array<const char*, 6> names = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  for (int side = 0; side < 6; ++side) {
    mesh::Patch p;
    p.family = names[static_cast<std::size_t>(side)];
    p.kind = s.kinds[static_cast<std::size_t>(side)];
    auto add = [&](std::initializer_list<mesh::index_t> nodes) {
      // Right-hand normal out of the domain: flip if the area vector points inwards.
      std::vector<mesh::index_t> v(nodes);
      Eigen::Vector3d c = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
      auto P = [&](mesh::index_t n) { return Eigen::Vector3d(m.x[n], m.y[n], m.z[n]); };
      for (auto n : v) c += P(n);
      c /= double(v.size());
      for (std::size_t q = 0; q < v.size(); ++q) a += (P(v[q]) - c).cross(P(v[(q + 1) % v.size()]) - c);
      const int axis = side / 2;
      const double out = side % 2 == 0 ? -1.0 : 1.0;
      if (a[axis] * out < 0) std::reverse(v.begin(), v.end());
      p.face_nodes.insert(p.face_nodes.end(), v.begin(), v.end());
      p.face_offsets.push_back(static_cast<mesh::index_t>(p.face_nodes.size()));
    };
    if (side < 2) {
      const int i = side == 0 ? 0 : s.nx;
      for (int k = 0; k < s.nz; ++k)
        for (int j = 0; j < s.ny; ++j) add({id(i, j, k), id(i, j + 1, k), id(i, j + 1, k + 1), id(i, j, k + 1)});
    } else if (side < 4) {
      const int j = side == 2 ? 0 : s.ny;
      for (int k = 0; k < s.nz; ++k)
        for (int i = 0; i < s.nx; ++i) add({id(i, j, k), id(i + 1, j, k), id(i + 1, j, k + 1), id(i, j, k + 1)});
    } else {
      const int k = side == 4 ? 0 : s.nz;
      for (int j = 0; j < s.ny; ++j)
        for (int i = 0; i < s.nx; ++i) {
          if (split(i, j)) {
            add({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k)});
            add({id(i, j, k), id(i + 1, j + 1, k), id(i, j + 1, k)});
          } else {
            add({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k)});
          }
        }
    }
    m.patches.push_back(std::move(p));
  }
  return m;
}

/// A smooth, non-affine distortion of the unit cube that keeps its faces planar-free but
/// the box's outer shape: interior nodes move by up to `amp` of the cube size.
inline std::function<Eigen::Vector3d(double, double, double)> distorted_unit_box(double amp, double lx = 1,
                                                                                double ly = 1, double lz = 1) {
  return [=](double a, double b, double c) {
    const double pi = 3.14159265358979323846;
    const double sa = std::sin(pi * a), sb = std::sin(pi * b), sc = std::sin(pi * c);
    const double x = a + amp * sa * std::sin(2 * pi * b) * sc;
    const double y = b + amp * sb * std::sin(2 * pi * c) * sa;
    const double z = c + amp * sc * std::sin(2 * pi * a) * sb;
    return Eigen::Vector3d(lx * x, ly * y, lz * z);
  };
}

}  // namespace dynstab::solver::testing
