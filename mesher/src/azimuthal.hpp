// Azimuthal distribution of the revolved grid: the N_k lines θ_k(x, r) around the axis.
//
// Fin sector m (fin m at roll angle φm, 0-based here) owns the lines k = m·n_per + l,
// l = 0 .. n_per − 1. Lines l = 0 .. n_gap span fin m's gap: l = 0 and l = n_gap bound the
// fin, θ = φm + A_l with, inside the fin box (x ∈ [x_front, x_te], r ∈ [R, r_tip]),
//   A_l = asin(s_l·h(x)/r),  s_l = sin ω_l / cos β,  ω_l = −(π/2 − β) + l(π − 2β)/n_gap,
// so the bounding lines lie on the wedge faces η = ±h(x) and the gap lines cut the
// leading-edge circle at equal angles ω_l (β: wedge half-angle). The lines l = n_gap ..
// n_per run from fin m's upper face to fin m+1's lower face, clustered at both by a Vinokur
// distribution with end spacing fin_surface_spacing. Outside the fin box both blend
// smoothly (weight b, C¹, over blend_length from the box, and towards the axis behind the
// base) into uniform spacing 2π/N_k, which is what they are far from the fins.
#pragma once

#include <vector>

#include "distribution.hpp"
#include "dynstab/geometry.hpp"
#include "dynstab/mesher.hpp"
#include "meridional.hpp"

namespace dynstab::mesher::detail {

struct Azimuthal {
  int n_fins = 0;
  int n_gap = 0, n_sector = 0, n_per = 0, n_total = 0;  // at this level
  int n_sector_design = 0;
  double fin_surface_spacing = 0.0;  // level-1 value (the sector distribution's design)
  double blend_length = 2.0;
  double x_front = 0, x_te = 0, r_body = 0.5, r_tip = 0;
  double wedge_half_angle = 0, le_radius = 0, le_center_x = 0;
  std::vector<double> phi;      // [n_fins] fin roll angles
  std::vector<double> s_gap;    // [n_gap + 1] s_l
  std::vector<double> omega;    // [n_gap + 1] ω_l
  const geometry::Shape* shape = nullptr;

  /// Wedge half-thickness h(x) of the fin section (the planar faces), D.
  double h(double x) const { return shape->fin_half_thickness(x); }
  /// Fills theta[0 .. n_total) for meridional point (x, r), r > 0.
  void angles(double x, double r, double* theta) const;
  /// Fin (0-based) whose gap line l ∈ [0, n_gap] azimuthal line k is, or −1.
  int gap_fin(int k, int& l) const;
  /// True when the cell between lines k and k+1 is inside fin gap (fin index out).
  bool cell_in_gap(int k, int& fin) const;
  /// Largest neighbour ratio of the sector distribution inside the fin box at this level.
  double max_sector_growth() const;
};

Azimuthal make_azimuthal(const geometry::Shape& shape, const MeshConfig& config, const Design& design, int level);

}  // namespace dynstab::mesher::detail
