// The first-order Rusanov-split operator's off-diagonal block (dynstab/implicit/lusgs.hpp),
// shared by the point and the line sweeps.
#pragma once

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

}  // namespace dynstab::implicit::detail
