#include "test_meshes.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>

namespace dynstab::motion::test {

using Eigen::Vector3d;

mesh::UnstructuredMesh structured_block(int ni, int nj, int nk,
                                        const std::function<Vector3d(int, int, int)>& position,
                                        const BlockSides& sides, bool periodic_k) {
  mesh::UnstructuredMesh m;
  const int nk_nodes = periodic_k ? nk : nk + 1;
  auto node = [&](int i, int j, int k) -> mesh::index_t {
    if (periodic_k) k %= nk;
    return static_cast<mesh::index_t>((k * (nj + 1) + j) * (ni + 1) + i);
  };
  for (int k = 0; k < nk_nodes; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        const Vector3d p = position(i, j, k);
        m.x.push_back(p.x());
        m.y.push_back(p.y());
        m.z.push_back(p.z());
      }
  auto pos = [&](mesh::index_t n) { return Vector3d(m.x[n], m.y[n], m.z[n]); };
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        std::array<mesh::index_t, 8> c = {node(i, j, k),     node(i + 1, j, k),     node(i + 1, j + 1, k),
                                          node(i, j + 1, k), node(i, j, k + 1),     node(i + 1, j, k + 1),
                                          node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        const double vol = (pos(c[1]) - pos(c[0])).cross(pos(c[3]) - pos(c[0])).dot(pos(c[4]) - pos(c[0]));
        if (vol < 0) {  // left-handed parametrisation: swap bottom and top
          std::swap(c[0], c[4]);
          std::swap(c[1], c[5]);
          std::swap(c[2], c[6]);
          std::swap(c[3], c[7]);
        }
        m.cell_nodes.insert(m.cell_nodes.end(), c.begin(), c.end());
        m.cell_offsets.push_back(static_cast<mesh::index_t>(m.cell_nodes.size()));
      }
  // Boundary faces, oriented away from their cell's centre.
  std::map<std::string, std::size_t> patch_of;
  auto add_face = [&](int side, std::array<mesh::index_t, 4> f, const Vector3d& cell_centre) {
    const std::string& fam = sides.family[side];
    if (fam.empty()) return;
    auto it = patch_of.find(fam);
    if (it == patch_of.end()) {
      it = patch_of.emplace(fam, m.patches.size()).first;
      mesh::Patch p;
      p.family = fam;
      p.kind = sides.kind[side];
      m.patches.push_back(p);
    }
    const Vector3d a = pos(f[2]) - pos(f[0]), b = pos(f[3]) - pos(f[1]);
    const Vector3d centre = 0.25 * (pos(f[0]) + pos(f[1]) + pos(f[2]) + pos(f[3]));
    if (a.cross(b).dot(centre - cell_centre) < 0) std::swap(f[1], f[3]);
    mesh::Patch& p = m.patches[it->second];
    p.face_nodes.insert(p.face_nodes.end(), f.begin(), f.end());
    p.face_offsets.push_back(static_cast<mesh::index_t>(p.face_nodes.size()));
  };
  auto centre = [&](int i, int j, int k) {
    Vector3d s = Vector3d::Zero();
    for (int d = 0; d < 8; ++d) s += pos(node(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1)));
    return Vector3d(s / 8.0);
  };
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j) {
      add_face(0, {node(0, j, k), node(0, j + 1, k), node(0, j + 1, k + 1), node(0, j, k + 1)}, centre(0, j, k));
      add_face(1, {node(ni, j, k), node(ni, j + 1, k), node(ni, j + 1, k + 1), node(ni, j, k + 1)}, centre(ni - 1, j, k));
    }
  for (int k = 0; k < nk; ++k)
    for (int i = 0; i < ni; ++i) {
      add_face(2, {node(i, 0, k), node(i + 1, 0, k), node(i + 1, 0, k + 1), node(i, 0, k + 1)}, centre(i, 0, k));
      add_face(3, {node(i, nj, k), node(i + 1, nj, k), node(i + 1, nj, k + 1), node(i, nj, k + 1)}, centre(i, nj - 1, k));
    }
  if (!periodic_k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        add_face(4, {node(i, j, 0), node(i + 1, j, 0), node(i + 1, j + 1, 0), node(i, j + 1, 0)}, centre(i, j, 0));
        add_face(5, {node(i, j, nk), node(i + 1, j, nk), node(i + 1, j + 1, nk), node(i, j + 1, nk)}, centre(i, j, nk - 1));
      }
  return m;
}

mesh::UnstructuredMesh warped_box(int n, double half_width, double warp, mesh::PatchKind kind,
                                  const std::string& family) {
  BlockSides sides;
  for (int s = 0; s < 6; ++s) {
    sides.family[s] = family;
    sides.kind[s] = kind;
  }
  const double h = 2.0 * half_width / n;
  auto position = [=](int i, int j, int k) {
    Vector3d p(-half_width + i * h, -half_width + j * h, -half_width + k * h);
    const bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
    if (interior) {
      const double s = warp * h;
      const double pi = std::numbers::pi;
      const double a = p.x() / half_width, b = p.y() / half_width, c = p.z() / half_width;
      p += s * Vector3d(std::sin(pi * b + 0.3) * std::cos(pi * c), std::sin(pi * c + 0.7) * std::cos(pi * a),
                        std::sin(pi * a + 1.1) * std::cos(pi * b));
    }
    return p;
  };
  return structured_block(n, n, n, position, sides);
}

mesh::UnstructuredMesh cylinder_annulus(int n_x, int n_r, int n_theta, double length, double r_out,
                                        double stretch, double bump) {
  BlockSides sides;
  sides.family[0] = "farfield";  // x = 0
  sides.family[1] = "outlet";
  sides.kind[1] = mesh::PatchKind::outlet;
  sides.family[2] = "body";
  sides.kind[2] = mesh::PatchKind::wall;
  sides.family[3] = "farfield";
  // Geometric radial distribution s_j in [0, 1].
  std::vector<double> s(n_r + 1, 0.0);
  for (int j = 1; j <= n_r; ++j) s[j] = s[j - 1] + std::pow(stretch, j - 1);
  for (double& v : s) v /= s[n_r];
  auto position = [=](int i, int j, int k) {
    const double pi = std::numbers::pi;
    const double x = length * i / n_x;
    const double r_wall = 0.5 + bump * std::pow(std::sin(pi * x / length), 2);
    const double r = r_wall + (r_out - r_wall) * s[j];
    const double theta = 2.0 * pi * k / n_theta;
    return Vector3d(x, r * std::cos(theta), r * std::sin(theta));
  };
  return structured_block(n_x, n_r, n_theta, position, sides, true);
}

}  // namespace dynstab::motion::test
