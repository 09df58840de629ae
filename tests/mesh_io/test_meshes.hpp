// Small hand-built meshes for the mesh I/O and quality tests: a box of hexes (optionally
// sheared, stretched or randomly distorted) and a cylinder of revolution with PENTA_6 cells
// on the axis. Patch faces are written out explicitly here (outward node order), not taken
// from the library's local face tables, so the tests check those tables too.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dynstab/mesh.hpp"

namespace dynstab::mesh::test {

inline void add_face(Patch& p, std::initializer_list<index_t> nodes) {
  p.face_nodes.insert(p.face_nodes.end(), nodes);
  p.face_offsets.push_back(static_cast<index_t>(p.face_nodes.size()));
}
inline Patch make_patch(std::string family, PatchKind kind) {
  Patch p;
  p.family = std::move(family);
  p.kind = kind;
  return p;
}
inline void add_cell(UnstructuredMesh& m, std::initializer_list<index_t> nodes) {
  m.cell_nodes.insert(m.cell_nodes.end(), nodes);
  m.cell_offsets.push_back(static_cast<index_t>(m.cell_nodes.size()));
}

/// A structured nx × ny × nz box of hexes with node (i, j, k) at place(i, j, k) (default:
/// the unit spacing grid). Patches: xmin (farfield), xmax (outlet), ymin, ymax, zmin, zmax
/// (walls).
inline UnstructuredMesh box_mesh(
    int nx, int ny, int nz,
    const std::function<std::array<double, 3>(int, int, int)>& place = {}) {
  UnstructuredMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<index_t>(i + (nx + 1) * (j + (ny + 1) * k)); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const std::array<double, 3> p =
            place ? place(i, j, k) : std::array<double, 3>{double(i), double(j), double(k)};
        m.x.push_back(p[0]);
        m.y.push_back(p[1]);
        m.z.push_back(p[2]);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        add_cell(m, {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                     id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                     id(i, j + 1, k + 1)});
  Patch xmin = make_patch("xmin", PatchKind::farfield), xmax = make_patch("xmax", PatchKind::outlet);
  Patch ymin = make_patch("ymin", PatchKind::wall), ymax = make_patch("ymax", PatchKind::wall);
  Patch zmin = make_patch("zmin", PatchKind::wall), zmax = make_patch("zmax", PatchKind::wall);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      add_face(xmin, {id(0, j, k), id(0, j, k + 1), id(0, j + 1, k + 1), id(0, j + 1, k)});
      add_face(xmax, {id(nx, j, k), id(nx, j + 1, k), id(nx, j + 1, k + 1), id(nx, j, k + 1)});
    }
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      add_face(ymin, {id(i, 0, k), id(i + 1, 0, k), id(i + 1, 0, k + 1), id(i, 0, k + 1)});
      add_face(ymax, {id(i, ny, k), id(i, ny, k + 1), id(i + 1, ny, k + 1), id(i + 1, ny, k)});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      add_face(zmin, {id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0)});
      add_face(zmax, {id(i, j, nz), id(i + 1, j, nz), id(i + 1, j + 1, nz), id(i, j + 1, nz)});
    }
  m.patches = {xmin, xmax, ymin, ymax, zmin, zmax};
  return m;
}

/// The box with spacing (hx, hy, hz) and every node moved by a uniform random amount in
/// [−amplitude, amplitude]·h per direction (boundary nodes too, so boundary quads warp).
inline UnstructuredMesh distorted_box_mesh(int nx, int ny, int nz, double amplitude,
                                           unsigned seed, double hx = 1.0, double hy = 0.7,
                                           double hz = 1.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  return box_mesh(nx, ny, nz, [&](int i, int j, int k) {
    return std::array<double, 3>{(i + u(rng)) * hx, (j + u(rng)) * hy, (k + u(rng)) * hz};
  });
}

/// A cylinder of radius r_max along x from 0 to length: n_theta sectors, n_r radial layers,
/// n_x axial layers; the innermost layer is PENTA_6 (axis node, two ring nodes), the rest
/// HEXA_8. Cells are numbered hexes first, then prisms (or interleaved, axial layer by
/// layer, if `interleave`). Patches: body (r = r_max, wall), farfield (x = 0, quads then
/// triangles), outlet (x = length, the same).
inline UnstructuredMesh ring_mesh(int n_theta, int n_r, int n_x, double r_max = 1.0,
                                  double length = 2.0, bool interleave = false) {
  UnstructuredMesh m;
  const int per_station = 1 + n_r * n_theta;  // axis node, then rings
  auto axis = [&](int k) { return static_cast<index_t>(k * per_station); };
  auto ring = [&](int k, int i, int j) {  // ring i = 1..n_r, sector line j (periodic)
    return static_cast<index_t>(k * per_station + 1 + (i - 1) * n_theta + (j % n_theta));
  };
  for (int k = 0; k <= n_x; ++k) {
    const double x = length * k / n_x;
    m.x.push_back(x);
    m.y.push_back(0.0);
    m.z.push_back(0.0);
    for (int i = 1; i <= n_r; ++i)
      for (int j = 0; j < n_theta; ++j) {
        const double r = r_max * i / n_r, t = 2.0 * std::numbers::pi * j / n_theta;
        m.x.push_back(x);
        m.y.push_back(r * std::cos(t));
        m.z.push_back(r * std::sin(t));
      }
  }
  // Bottom face at x_k counter-clockwise seen from +x (r̂ × θ̂ = x̂), top face at x_{k+1}.
  auto add_hexes = [&](int k) {
    for (int i = 1; i < n_r; ++i)
      for (int j = 0; j < n_theta; ++j)
        add_cell(m, {ring(k, i, j), ring(k, i + 1, j), ring(k, i + 1, j + 1), ring(k, i, j + 1),
                     ring(k + 1, i, j), ring(k + 1, i + 1, j), ring(k + 1, i + 1, j + 1),
                     ring(k + 1, i, j + 1)});
  };
  auto add_prisms = [&](int k) {
    for (int j = 0; j < n_theta; ++j)
      add_cell(m, {axis(k), ring(k, 1, j), ring(k, 1, j + 1), axis(k + 1), ring(k + 1, 1, j),
                   ring(k + 1, 1, j + 1)});
  };
  if (interleave) {
    for (int k = 0; k < n_x; ++k) {
      add_prisms(k);
      add_hexes(k);
    }
  } else {
    for (int k = 0; k < n_x; ++k) add_hexes(k);
    for (int k = 0; k < n_x; ++k) add_prisms(k);
  }
  Patch body = make_patch("body", PatchKind::wall);
  Patch farfield = make_patch("farfield", PatchKind::farfield);
  Patch outlet = make_patch("outlet", PatchKind::outlet);
  for (int k = 0; k < n_x; ++k)
    for (int j = 0; j < n_theta; ++j)
      add_face(body, {ring(k, n_r, j), ring(k, n_r, j + 1), ring(k + 1, n_r, j + 1),
                      ring(k + 1, n_r, j)});
  // End faces: quads first, then the triangles at the axis (the order write_cgns keeps).
  for (int j = 0; j < n_theta; ++j) {
    for (int i = 1; i < n_r; ++i) {
      add_face(farfield, {ring(0, i, j), ring(0, i, j + 1), ring(0, i + 1, j + 1),
                          ring(0, i + 1, j)});
      add_face(outlet, {ring(n_x, i, j), ring(n_x, i + 1, j), ring(n_x, i + 1, j + 1),
                        ring(n_x, i, j + 1)});
    }
  }
  for (int j = 0; j < n_theta; ++j) {
    add_face(farfield, {axis(0), ring(0, 1, j + 1), ring(0, 1, j)});  // normal −x
    add_face(outlet, {axis(n_x), ring(n_x, 1, j), ring(n_x, 1, j + 1)});
  }
  m.patches = {body, farfield, outlet};
  return m;
}

/// Volume of the ring mesh: a prism on the regular n-gon inscribed in the circle.
inline double ring_volume(int n_theta, double r_max, double length) {
  return length * 0.5 * n_theta * r_max * r_max * std::sin(2.0 * std::numbers::pi / n_theta);
}

}  // namespace dynstab::mesh::test
