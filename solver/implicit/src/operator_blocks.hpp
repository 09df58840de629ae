// Blocks of LU-SGS's first-order operators (dynstab/implicit/lusgs.hpp): the flux Jacobian
// applied to an increment (the Rusanov split's off-diagonal block, shared by the point and
// the line sweeps) and the central-upwind operator's diagonal solve.
#pragma once

#include <cmath>

namespace dynstab::implicit::detail {

// out = ½[A(q; S, φ_s) d − βλ d]: the off-diagonal block of a neighbour with state q
// (ρ, u, v, w, ρH; body axes), applied to its increment d. A = ∂(F·S)/∂U of the ALE flux
// F·S = [ρθ, ρUθ + pS, ρHθ + pφ_s], θ = U·S − φ_s (Eqs. 2.16–2.18), exactly:
//   ΔU_vel = (Δm − UΔρ)/ρ,  Δθ = ΔU_vel·S,  Δp = (γ−1)(ΔE − U·Δm + ½|U|²Δρ)
//   Δ(ρθ) = Δm·S − φ_sΔρ,  Δ(ρUθ + pS) = Δm θ + ρU Δθ + Δp S,
//   Δ(ρHθ + pφ_s) = (ΔE + Δp)θ + ρH Δθ + Δp φ_s.
inline void off_diagonal(const double* q, double sx, double sy, double sz_, double phi, double beta_lambda,
                         const double* d, double gm1, double* out) {
  const double rho = q[0], u = q[1], v = q[2], w = q[3], rh = q[4];
  const double inv = 1.0 / rho;
  const double theta = u * sx + v * sy + w * sz_ - phi;
  const double du = (d[1] - u * d[0]) * inv, dv = (d[2] - v * d[0]) * inv, dw = (d[3] - w * d[0]) * inv;
  const double dtheta = du * sx + dv * sy + dw * sz_;
  const double dp = gm1 * (d[4] - (u * d[1] + v * d[2] + w * d[3]) + 0.5 * (u * u + v * v + w * w) * d[0]);
  out[0] = 0.5 * (d[1] * sx + d[2] * sy + d[3] * sz_ - phi * d[0] - beta_lambda * d[0]);
  out[1] = 0.5 * (d[1] * theta + rho * u * dtheta + dp * sx - beta_lambda * d[1]);
  out[2] = 0.5 * (d[2] * theta + rho * v * dtheta + dp * sy - beta_lambda * d[2]);
  out[3] = 0.5 * (d[3] * theta + rho * w * dtheta + dp * sz_ - beta_lambda * d[3]);
  out[4] = 0.5 * ((d[4] + dp) * theta + rh * dtheta + dp * phi - beta_lambda * d[4]);
}

// out = (A(q; S, φ_s) + μI)⁻¹ r: the diagonal solve of the central-upwind operator, whose
// diagonal block D = A(S̃, φ̃) + μI is one flux Jacobian (A is linear in S and φ_s) shifted
// by μ > 0. A(S, φ_s) = A(S, 0) − φ_s I has the eigenvalues θ (three times) and θ ± c|S|,
// θ = U·S − φ_s, and the eigenvectors of the fixed face, so any function of it acts as (the
// decomposition of Swanson & Turkel, J. Comput. Phys. 101, 1992, written for f(λ) = 1/(λ + μ)):
//   f(A) r = f(θ) r + δ₁ [1, U, H] + δ₂ [0, n, V_n],   n = S/|S|, V_n = U·n,
//   δ₁ = a₁ Δp/c² + a₂ ρΔV_n,  δ₂ = a₁ ρΔV_n + a₂ Δp,  ρΔV_n = n·Δm − V_n Δρ,
//   a₁ = ½[f(θ + c|S|) + f(θ − c|S|)] − f(θ),  a₂ = [f(θ + c|S|) − f(θ − c|S|)]/(2c),
// Δp = (γ−1)(ΔE − U·Δm + ½|U|²Δρ) of r. Every θ-eigenvalue plus μ is positive where D comes
// from the central-upwind faces (lusgs.cpp), so no division by zero.
inline void shifted_jacobian_solve(const double* q, double sx, double sy, double sz_, double phi, double mu,
                                   const double* r, double gm1, double* out) {
  const double u = q[1], v = q[2], w = q[3], c = q[5];
  const double h = q[4] / q[0];
  const double mag = std::sqrt(sx * sx + sy * sy + sz_ * sz_);
  const double inv_mag = mag > 0.0 ? 1.0 / mag : 0.0;
  const double nx = sx * inv_mag, ny = sy * inv_mag, nz = sz_ * inv_mag;
  const double theta = u * sx + v * sy + w * sz_ - phi;
  const double cs = c * mag;
  const double fu = 1.0 / (theta + mu), fp = 1.0 / (theta + cs + mu), fm = 1.0 / (theta - cs + mu);
  const double a1 = 0.5 * (fp + fm) - fu, a2 = (fp - fm) / (2.0 * c);
  const double vn = u * nx + v * ny + w * nz;
  const double dp = gm1 * (r[4] - (u * r[1] + v * r[2] + w * r[3]) + 0.5 * (u * u + v * v + w * w) * r[0]);
  const double rdvn = r[1] * nx + r[2] * ny + r[3] * nz - vn * r[0];
  const double d1 = a1 * dp / (c * c) + a2 * rdvn;
  const double d2 = a1 * rdvn + a2 * dp;
  out[0] = fu * r[0] + d1;
  out[1] = fu * r[1] + d1 * u + d2 * nx;
  out[2] = fu * r[2] + d1 * v + d2 * ny;
  out[3] = fu * r[3] + d1 * w + d2 * nz;
  out[4] = fu * r[4] + d1 * h + d2 * vn;
}

}  // namespace dynstab::implicit::detail
