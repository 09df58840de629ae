// One-dimensional grid-point distributions along a block edge.
//
// A Distribution is a continuous, monotone map s(ξ) of ξ ∈ [0, 1] onto [0, length],
// designed for n_design cells (the design level); a level samples it at ξ = i/n. Two kinds:
//   geometric  one end spacing a given:  s(ξ) = a (g^(Nξ) − 1)/(g − 1), N = n_design, g
//              chosen so s(1) = length (g < 1 when N·a > length), exact first cell a;
//   vinokur    both ends given: Vinokur's two-sided tanh (or tan) stretching
//              (J. Comput. Phys. 50, 1983, 215–234): u = ½(1 + tanh(Δy(ξ − ½))/tanh(Δy/2)),
//              s = u/(A + (1 − A)u), A = √(S0/S1), B = √(S0·S1) = sinh(Δy)/Δy,
//              S0,1 = length/(N Δs0,1); the slopes at the ends match the spacings.
#pragma once

#include <string>
#include <vector>

namespace dynstab::mesher::detail {

struct Distribution {
  enum class Kind { uniform, geometric, vinokur };
  Kind kind = Kind::uniform;
  double length = 1.0;
  int n_design = 1;
  bool from_end = false;  // geometric: the given spacing is at ξ = 1
  double a = 0.0;         // geometric: first spacing
  double g = 1.0;         // geometric: ratio per design cell
  double A = 1.0, dy = 0.0;
  int branch = 0;  // vinokur: +1 tanh (B > 1), −1 tan (B < 1), 0 near-linear

  /// s(ξ), ξ ∈ [0, 1] (clamped), in [0, length].
  double operator()(double xi) const;
  /// n + 1 points s(i/n), exact end points 0 and length.
  std::vector<double> sample(int n) const;
};

Distribution make_uniform(double length);
/// Geometric growth from `spacing` at the start (from_end = false) or at the end.
Distribution make_geometric(double length, int n_design, double spacing, bool from_end);
/// Vinokur two-sided stretching with end spacings `first` and `last`.
Distribution make_vinokur(double length, int n_design, double first, double last);

/// Largest ratio max(Δ_i+1/Δ_i, Δ_i/Δ_i+1) of neighbouring intervals of the points.
double max_ratio(const std::vector<double>& points);

/// What a block edge must satisfy at the design level (n_design = factor·u cells, u the
/// level-0 count, factor = design level + 1).
struct EdgeSpec {
  std::string name;             // "nose wall", ... (for messages)
  double length = 0.0;
  double first = 0.0;           // spacing at the start, 0 = free
  double last = 0.0;            // spacing at the end, 0 = free
  std::string first_key, last_key;  // [mesh] keys of the spacings (for messages)
  double max_spacing = 0.0;     // largest cell, 0 = none
  int min_unit = 1;             // at least this many level-0 cells
};

/// The distribution with the fewest level-0 cells u (n_design = factor·u) whose sampling
/// has neighbour ratios ≤ max_growth, end cells within max_growth of the requested spacings
/// and no cell above max_spacing. Throws InputError naming the spacing keys when a spacing
/// does not fit its edge or no count up to a limit satisfies the bound.
Distribution design_edge(const EdgeSpec& spec, double max_growth, int factor, int& unit_out);

}  // namespace dynstab::mesher::detail
