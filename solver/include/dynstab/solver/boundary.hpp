// Boundary conditions (paper Table 2.1), one small function each, chosen per patch by its
// kind. Each returns the state on the boundary face from the owner cell's state `in`, the
// outward unit normal n̂ (out of the domain) and the face's grid normal speed u_s·n̂; the
// boundary flux is then the exact flux of that state (flux_euler), as OpenFOAM does with
// patch values. All velocities in body axes.
//
//   slip wall  p, T zero gradient; U tangential relative to the moving wall:
//              U_b = U − ((U·n̂) − u_s·n̂) n̂ (movingWallSlip). Its flux is exactly
//              (0, p S, p φ_s): no mass crosses the wall.
//   far field  characteristic (Riemann-invariant) condition with the free stream: with
//              u_n relative to the face, R+ = u_n + 2c/(γ−1) from inside, R− = u_n∞ − 2c∞/(γ−1)
//              from the free stream; entropy and tangential velocity from the upwind side;
//              supersonic inflow takes the free stream, supersonic outflow the interior.
//   outlet     the same characteristic condition (non-reflecting for the outgoing waves,
//              an equivalent of waveTransmissive, Eqs. 2.13–2.15, that needs no time level):
//              supersonic outflow extrapolates, subsonic outflow takes R− from the free
//              stream, back-flow enters with the free-stream entropy.
#pragma once

#include <cmath>
#include <string_view>

#include "dynstab/solver/gas.hpp"

namespace dynstab::solver {

enum class BoundaryCondition { slip_wall, farfield, outlet };
inline constexpr std::string_view boundary_condition_names[] = {"slip_wall", "farfield", "outlet"};
inline std::string_view boundary_condition_name(BoundaryCondition b) {
  return boundary_condition_names[static_cast<int>(b)];
}

inline Primitive bc_slip_wall(const Primitive& in, const Vec3& n, double grid_normal_speed) {
  const double un = in.u * n.x() + in.v * n.y() + in.w * n.z() - grid_normal_speed;
  return {in.rho, in.u - un * n.x(), in.v - un * n.y(), in.w - un * n.z(), in.p};
}

/// Characteristic far-field state; `inf` is the free stream in the same axes as `in`.
inline Primitive bc_characteristic(const Primitive& in, const Primitive& inf, const Vec3& n,
                                   double grid_normal_speed, double gamma) {
  const double un_in = in.u * n.x() + in.v * n.y() + in.w * n.z() - grid_normal_speed;
  const double c_in = std::sqrt(gamma * in.p / in.rho);
  if (un_in >= c_in) return in;  // supersonic outflow: everything leaves
  const double un_inf = inf.u * n.x() + inf.v * n.y() + inf.w * n.z() - grid_normal_speed;
  const double c_inf = std::sqrt(gamma * inf.p / inf.rho);
  if (un_inf <= -c_inf) return inf;  // supersonic inflow: everything enters
  // Subsonic: one invariant from each side.
  const double r_plus = un_in + 2.0 * c_in / (gamma - 1.0);
  const double r_minus = un_inf - 2.0 * c_inf / (gamma - 1.0);
  const double un_b = 0.5 * (r_plus + r_minus);
  const double c_b = 0.25 * (gamma - 1.0) * (r_plus - r_minus);
  const Primitive& up = un_b > 0.0 ? in : inf;  // entropy and tangential velocity
  const double un_up = up.u * n.x() + up.v * n.y() + up.w * n.z() - grid_normal_speed;
  const double entropy = up.p / std::pow(up.rho, gamma);
  const double rho_b = std::pow(c_b * c_b / (gamma * entropy), 1.0 / (gamma - 1.0));
  const double dun = un_b - un_up;
  return {rho_b, up.u + dun * n.x(), up.v + dun * n.y(), up.w + dun * n.z(),
          rho_b * c_b * c_b / gamma};
}

inline Primitive bc_farfield(const Primitive& in, const Primitive& inf, const Vec3& n,
                             double grid_normal_speed, double gamma) {
  return bc_characteristic(in, inf, n, grid_normal_speed, gamma);
}

inline Primitive bc_outlet(const Primitive& in, const Primitive& inf, const Vec3& n,
                           double grid_normal_speed, double gamma) {
  return bc_characteristic(in, inf, n, grid_normal_speed, gamma);
}

}  // namespace dynstab::solver
