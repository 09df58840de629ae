// Numerical fluxes through one face: Kurganov–Noelle–Petrova central-upwind (paper
// Eqs. 2.6–2.10; OpenFOAM's rhoCentralFoam), with the face moving (ALE, Eqs. 2.16–2.18).
//
// With the volume fluxes relative to the moving face φ± = U±·S − φ_s (φ_s = ∫ U_s·n dA,
// OpenFOAM's `phiv_pos -= mesh.phi()`) and c± the speeds of sound:
//   a+ = max(φ+ + c+|S|, φ− + c−|S|, 0),  a− = min(φ+ − c+|S|, φ− − c−|S|, 0)      (2.8)
//   α = a+/(a+ − a−),  ω = α a− (≤ 0)                                             (2.9–2.10)
//   F = α F(q+) + (1 − α) F(q−) − ω (q− − q+)                                      (2.6–2.7)
// where F(q) = [ρφ, ρUφ + pS, (ρE + p)φ + p φ_s] with the relative φ. The last energy term
// is the pressure work of the moving face (ρ(U − U_s)E + pU = ρ(U − U_s)H + pU_s).
// Kurganov–Tadmor ("kt", OpenFOAM's Tadmor) uses α = ½ and ω = −½ max(a+, −a−).
// Both are exact for equal states: F(q, q) = F(q).
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

#include "dynstab/solver/gas.hpp"

namespace dynstab::solver {

enum class FluxScheme { knp, kt };
inline constexpr std::string_view flux_scheme_names[] = {"knp", "kt"};
inline std::string_view flux_scheme_name(FluxScheme f) { return flux_scheme_names[static_cast<int>(f)]; }

/// Flux integrated over a face (per unit time): mass, momentum (components in the axes of
/// the velocities given), energy; and the largest wave speed relative to the face.
struct FaceFlux {
  double mass = 0.0, mom_x = 0.0, mom_y = 0.0, mom_z = 0.0, energy = 0.0;
  double wave_speed = 0.0;  // λ = max |a±| / |S|, for the CFL condition
  double wave_area = 0.0;   // λ|S|
};

struct FluxKnpTag { static constexpr bool tadmor = false; };
struct FluxKtTag { static constexpr bool tadmor = true; };

/// The KNP one-sided local speeds of a face and its weights, from the volume fluxes relative
/// to the face φ_l, φ_r and the sound speeds times |S| of the two sides (l: the side S leaves):
///   a+ = max(φ_l + cs_l, φ_r + cs_r, 0),  a− = min(φ_l − cs_l, φ_r − cs_r, 0)    (2.8)
///   α = a+/(a+ − a−),  ω = α a−                                                 (2.9–2.10)
/// The residual's flux (below) and the implicit operator that linearises it
/// (dynstab/implicit/lusgs.hpp) share them.
struct KnpWeights {
  double a_plus, a_minus, alpha, omega;
};
inline KnpWeights knp_weights(double phi_l, double cs_l, double phi_r, double cs_r) {
  KnpWeights k;
  k.a_plus = std::max({phi_l + cs_l, phi_r + cs_r, 0.0});
  k.a_minus = std::min({phi_l - cs_l, phi_r - cs_r, 0.0});
  k.alpha = k.a_plus / (k.a_plus - k.a_minus);
  k.omega = k.a_minus * k.alpha;
  return k;
}

/// The kernel: states q+ (side the area vector S leaves) and q− with their sound speeds,
/// area vector S = n̂|S|, |S| and the grid volume flux φ_s = ∫ U_s·n dA; γ the ratio of
/// specific heats.
template <class Tag>
inline FaceFlux flux_central_upwind(const Primitive& l, const Primitive& r, double c_l, double c_r,
                                    double sx, double sy, double sz, double mag_s, double phi_s,
                                    double gamma) {
  // 1. Volume fluxes relative to the moving face and sound speeds times |S|.
  const double phi_l = l.u * sx + l.v * sy + l.w * sz - phi_s;
  const double phi_r = r.u * sx + r.v * sy + r.w * sz - phi_s;
  const double cs_l = c_l * mag_s;
  const double cs_r = c_r * mag_s;
  // 2. One-sided local speeds (Eq. 2.8) and weights (Eqs. 2.9–2.10).
  const KnpWeights k = knp_weights(phi_l, cs_l, phi_r, cs_r);
  const double ap = k.a_plus, am = k.a_minus;
  double a_pos, a_sf;
  if constexpr (Tag::tadmor) {
    a_pos = 0.5;
    a_sf = -0.5 * std::max(ap, -am);
  } else {
    a_pos = k.alpha;
    a_sf = k.omega;
  }
  const double a_neg = 1.0 - a_pos;
  // 3. Weighted one-sided fluxes plus the diffusive term (Eq. 2.6).
  const double aphi_l = a_pos * phi_l - a_sf;
  const double aphi_r = a_neg * phi_r + a_sf;
  const double p_face = a_pos * l.p + a_neg * r.p;
  const double inv_gm1 = 1.0 / (gamma - 1.0);  // loop-invariant once inlined
  const double e_l = l.p * inv_gm1 + 0.5 * l.rho * (l.u * l.u + l.v * l.v + l.w * l.w);
  const double e_r = r.p * inv_gm1 + 0.5 * r.rho * (r.u * r.u + r.v * r.v + r.w * r.w);
  FaceFlux f;
  f.mass = aphi_l * l.rho + aphi_r * r.rho;
  f.mom_x = aphi_l * l.rho * l.u + aphi_r * r.rho * r.u + p_face * sx;
  f.mom_y = aphi_l * l.rho * l.v + aphi_r * r.rho * r.v + p_face * sy;
  f.mom_z = aphi_l * l.rho * l.w + aphi_r * r.rho * r.w + p_face * sz;
  f.energy = aphi_l * (e_l + l.p) + aphi_r * (e_r + r.p) + a_sf * (l.p - r.p) + phi_s * p_face;
  f.wave_area = std::max(ap, -am);
  f.wave_speed = f.wave_area / mag_s;
  return f;
}

/// The kernel with the sound speeds computed from the states.
template <class Tag>
inline FaceFlux flux_central_upwind(const Primitive& l, const Primitive& r, double sx, double sy,
                                    double sz, double mag_s, double phi_s, double gamma) {
  return flux_central_upwind<Tag>(l, r, std::sqrt(gamma * l.p / l.rho), std::sqrt(gamma * r.p / r.rho),
                                  sx, sy, sz, mag_s, phi_s, gamma);
}

/// KNP flux through a face of unit normal n̂ (from `left` to `right`) and `area`, moving
/// with normal speed `grid_normal_speed` (zero on a fixed mesh): ∫_f F·n dA.
inline FaceFlux flux_knp(const Primitive& left, const Primitive& right, const Vec3& n_hat,
                         double area, double grid_normal_speed, double gamma = 1.4) {
  return flux_central_upwind<FluxKnpTag>(left, right, n_hat.x() * area, n_hat.y() * area,
                                         n_hat.z() * area, area, grid_normal_speed * area, gamma);
}

/// Kurganov–Tadmor (the central special case of KNP) with the same signature.
inline FaceFlux flux_kt(const Primitive& left, const Primitive& right, const Vec3& n_hat,
                        double area, double grid_normal_speed, double gamma = 1.4) {
  return flux_central_upwind<FluxKtTag>(left, right, n_hat.x() * area, n_hat.y() * area,
                                        n_hat.z() * area, area, grid_normal_speed * area, gamma);
}

/// The exact Euler flux of one state through a moving face of area vector S:
/// ∫_f [ρ(U − U_s)·n (1, U, E) + p (0, n, U_s·n)] dA = [ρφ, ρUφ + pS, (ρE + p)φ + pφ_s]
/// with φ = U·S − φ_s (Eqs. 2.16–2.18); wave_speed = |φ|/|S| + c.
inline FaceFlux flux_euler_area(const Primitive& q, double sx, double sy, double sz, double mag_s,
                                double phi_s, double gamma) {
  const double phi = q.u * sx + q.v * sy + q.w * sz - phi_s;
  const double e = q.p / (gamma - 1.0) + 0.5 * q.rho * (q.u * q.u + q.v * q.v + q.w * q.w);
  FaceFlux f;
  f.mass = q.rho * phi;
  f.mom_x = q.rho * q.u * phi + q.p * sx;
  f.mom_y = q.rho * q.v * phi + q.p * sy;
  f.mom_z = q.rho * q.w * phi + q.p * sz;
  f.energy = (e + q.p) * phi + q.p * phi_s;
  f.wave_speed = std::abs(phi) / mag_s + std::sqrt(gamma * q.p / q.rho);
  f.wave_area = f.wave_speed * mag_s;
  return f;
}

/// flux_euler_area for a unit normal, area and grid normal speed.
inline FaceFlux flux_euler(const Primitive& q, const Vec3& n_hat, double area,
                           double grid_normal_speed, double gamma = 1.4) {
  return flux_euler_area(q, n_hat.x() * area, n_hat.y() * area, n_hat.z() * area, area,
                         grid_normal_speed * area, gamma);
}

}  // namespace dynstab::solver
