// The 2-D structured grid of the meridional half-plane (x, r ≥ 0) in four blocks (see
// mesher.hpp): nose (C-block), body, wake, core. Coordinates in D.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "distribution.hpp"
#include "dynstab/geometry.hpp"
#include "dynstab/mesher.hpp"

namespace dynstab::mesher::detail {

/// Boundary tag of a meridional edge (what its revolved faces are), or interior.
enum class EdgeTag : std::int8_t { interior = -1, nose, body, base, farfield, outlet, axis };

/// Level-independent design: the distribution of every block edge and its level-0 count u
/// (level L has (L + 1)·u cells on that edge).
struct Design {
  bool fins = false;
  // stations (D)
  double x_tip = 0, x_junction = 0, x_front = 0, x_te = 0, x_base = 0, x_out = 0;
  // mesh.wake_max_spacing: the first u_near_wake level-0 cells of `wake` reach x_wake_cap,
  // far_wake (u_far_wake cells, uniform) goes on to the outlet; no cap: u_near_wake = u_wake,
  // x_wake_cap = x_out, u_far_wake = 0.
  double x_wake_cap = 0;
  double r_body = 0.5, r_tip = 0, r_far = 0;
  double nose_wall_length = 0, farfield_length = 0;
  // edges
  Distribution nose_wall, nose_farfield, cylinder, fin, aft, wake, far_wake, span, outer, core;
  int u_nose = 0, u_cylinder = 0, u_fin = 0, u_aft = 0, u_wake = 0, u_near_wake = 0, u_far_wake = 0, u_span = 0, u_outer = 0, u_core = 0;
  // azimuthal (level-0 counts)
  int u_gap = 0;     // cells across a fin gap
  int u_sector = 0;  // cells between two fins (fins) or around the axis (no fins)
  int n_sector_design = 0;  // level-1 sector count the sector distribution is designed for
};

/// Designs every edge from the parameters (throws InputError naming bad ones).
Design make_design(const geometry::Shape& shape, const MeshConfig& config);

struct MeridionalGrid {
  std::vector<double> x, r;                  // [n_nodes]
  std::vector<std::array<std::int32_t, 4>> quad;  // nodes (i,j), (i+1,j), (i+1,j+1), (i,j+1): counter-clockwise in (x, r)
  std::vector<Block> quad_block;
  std::vector<std::int32_t> quad_i, quad_j;  // indices within the block
  std::vector<std::array<EdgeTag, 4>> quad_edge;  // tags of edges (p0p1, p1p2, p2p3, p3p0)
  std::vector<char> quad_in_fin_box;
  std::vector<BlockSize> blocks;
  double max_growth = 1.0;  // largest neighbour ratio over the sampled edge distributions
  int n_nodes() const { return static_cast<int>(x.size()); }
  int n_quads() const { return static_cast<int>(quad.size()); }
};

/// Samples the design at `level` and builds the meridional grid.
MeridionalGrid build_meridional(const geometry::Shape& shape, const Design& design, int level);

}  // namespace dynstab::mesher::detail
