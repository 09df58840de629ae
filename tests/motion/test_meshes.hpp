// Small analytic meshes for the motion tests, built in memory (no mesher needed).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "dynstab/mesh.hpp"

namespace dynstab::motion::test {

/// Names and kinds of the six sides of a structured block, in the order
/// i = 0, i = ni, j = 0, j = nj, k = 0, k = nk. An empty family merges nothing: each side
/// with a family becomes one patch (sides with the same family are merged).
struct BlockSides {
  std::string family[6];
  mesh::PatchKind kind[6] = {mesh::PatchKind::farfield, mesh::PatchKind::farfield, mesh::PatchKind::farfield,
                             mesh::PatchKind::farfield, mesh::PatchKind::farfield, mesh::PatchKind::farfield};
};

/// A structured ni × nj × nk block of hexes with nodes at position(i, j, k). With
/// periodic_k the k = nk nodes are the k = 0 nodes (an O-grid) and the k sides are absent.
/// Cells are ordered so their volume is positive; patch faces point out of the domain.
mesh::UnstructuredMesh structured_block(int ni, int nj, int nk,
                                        const std::function<Eigen::Vector3d(int, int, int)>& position,
                                        const BlockSides& sides, bool periodic_k = false);

/// A box [x0, x1] × [y0, y1] × [z0, z1] with interior nodes displaced by a smooth warp of
/// relative size `warp` (0: Cartesian), every side one patch of `kind` named `family`.
mesh::UnstructuredMesh warped_box(int n, double half_width, double warp, mesh::PatchKind kind,
                                  const std::string& family);

/// An annular O-grid around the body of revolution r = 0.5 + bump·sin²(πx/length) (wall
/// "body"), x in [0, length], out to r = r_out ("farfield"), inflow side x = 0 ("farfield")
/// and outlet x = length ("outlet"). Radial spacing stretched geometrically by `stretch`.
/// Axis along x, (y, z) = r(cos θ, sin θ), θ uniform.
mesh::UnstructuredMesh cylinder_annulus(int n_x, int n_r, int n_theta, double length, double r_out,
                                        double stretch = 1.15, double bump = 0.0);

}  // namespace dynstab::motion::test
