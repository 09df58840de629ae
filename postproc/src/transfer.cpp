// Reference-point (CG) transfer of loads and pitch derivatives.
//
// Static (rigid body): M_b = Σ (r − r_b) × F = M_a + (r_a − r_b) × F. With r_a − r_b =
// (−d, 0, 0), d = x_b − x_a (mesh frame, x aft), (−d,0,0) × F = (0, d Fz, −d Fy), so in
// body-axis coefficients (Cm = My/(qSD), Cn = −Mz/(qSD), CN = Fz/(qS), CY = Fy/(qS)):
//   Cm_b = Cm_a + d CN,   Cn_b = Cn_a + d CY,   Cl, CA, CY, CN unchanged.
//
// Dynamic (linear model, Eqs. 3.3 and 3.11, time τ = 2Vt/D so q* = dθ/dτ, α̇* = dα/dτ):
// a point P of the body at x_P sees α_P = α_R + 2 (x_P − x_R) q* (a nose-up rotation
// moves the points aft of R down, v_P = v_R + ω × (r_P − r_R), which raises their α). A pitch about b (α_b = θ) is therefore,
// about a, a pitch plus a plunge: α_a = θ − 2 d q*, α̇_a* = q* − 2 d q̇*. Substituting in
//   CN = CN0 + CNα α_a + CNα̇ α̇_a* + CNq q*,  Cm_a = Cm0 + Cmα α_a + Cmα̇ α̇_a* + Cmq q*,
// and Cm_b = Cm_a + d CN, the terms in θ and q* give
//   CNα_b = CNα,                     Cmα_b = Cmα + d CNα,
//   (CNq + CNα̇)_b = (CNq + CNα̇) − 2 d CNα,
//   (Cmq + Cmα̇)_b = (Cmq + Cmα̇) + d (CNq + CNα̇) − 2 d Cmα − 2 d² CNα.
// The q̇* terms (−2d Cα̇ q̇*) are in phase with θ in a harmonic motion (q̇* = −k² θ) and
// shift the in-phase derivatives measured about b by 2 d k² (Cmα̇ + d CNα̇), resp.
// 2 d k² CNα̇; they do not touch the damping sums. Separating Cα̇ from Cq needs a plunge
// run, which the transfer does not have: it is exact for the damping, O(k²) for Cmα.
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"

namespace dynstab::postproc {

Coefficients transfer_static(const Coefficients& a, double x_a, double x_b) {
  const double d = x_b - x_a;
  Coefficients b = a;
  b.Cm = a.Cm + d * a.CN;
  b.Cn = a.Cn + d * a.CY;
  return b;
}

LoadHistory transfer_history(const LoadHistory& history, double x_a, double x_b) {
  const double d = x_b - x_a;
  LoadHistory out = history;
  std::vector<std::string> prefixes = {""};
  for (const auto& f : history.families()) prefixes.push_back(f + ".");
  for (const auto& g : history.components) prefixes.push_back(g + ".");
  for (const auto& pre : prefixes) {
    auto& cm = out.column(pre + "Cm");
    auto& cn = out.column(pre + "Cn");
    const auto& fz = history.column(pre + "CN");
    const auto& fy = history.column(pre + "CY");
    for (std::size_t r = 0; r < cm.size(); ++r) {
      cm[r] += d * fz[r];
      cn[r] += d * fy[r];
    }
  }
  return out;
}

PitchDerivatives transfer_pitch(const PitchDerivatives& a, double x_b) {
  const double d = x_b - a.x_ref;
  PitchDerivatives b;
  b.x_ref = x_b;
  b.CN_alpha = a.CN_alpha;
  b.Cm_alpha = a.Cm_alpha + d * a.CN_alpha;
  b.CN_damping = a.CN_damping - 2.0 * d * a.CN_alpha;
  b.Cm_damping = a.Cm_damping + d * (a.CN_damping - 2.0 * a.Cm_alpha) - 2.0 * d * d * a.CN_alpha;
  return b;
}

}  // namespace dynstab::postproc
