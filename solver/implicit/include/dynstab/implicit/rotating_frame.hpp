// Steady solution in the rotating body frame, for a body rolling at a constant rate about
// the free-stream direction (constant roll rate at α = 0, docs/design.md §4, §8).
//
// The solver keeps the momentum in inertial components; the residual with the frame
// (R, ω_body) gives dU/dt = R f(RᵀU), f the body-axis flux balance of the moving mesh
// (grid flux φ_s = v_o·S + ω·G, Eqs. 2.16–2.19). In body components U_b = RᵀU (absolute
// velocity, body axes) and with Rᵀ dR/dt = [ω]×:
//   dU_b/dt = f(U_b) − ω × (ρU)_b        (momentum; mass and energy without source)
// The free stream seen in the body frame, RᵀU∞, is constant when ω is parallel to it, and
// then so is every term: the rolling flow is a steady state of
//   r(U_b) = f(U_b) − [0, ω × (ρU)_b, 0] = 0,   f = Residual::evaluate(U_b, {R = I, ω, CG}).
// At α = 0 the free stream is (M, 0, 0) in the body frame and ω = −p e_x (p right-handed
// about the forward axis −x). One steady solve gives Cl at p*, and Clp = C̄l/p*
// (paper Eq. 3.17, Cl₀ = 0 by the fins' symmetry) or (C̄l₂ − C̄l₁)/(p₂* − p₁*) (Eq. 3.16).
// The LU-SGS operator leaves out the source's (skew) Jacobian.
#pragma once

#include <Eigen/Core>

#include "dynstab/implicit/steady.hpp"

namespace dynstab::implicit {

class RotatingFrameResidual {
 public:
  /// ω_body (rad per D/c∞) must be parallel to the free stream in the body frame at R = I,
  /// i.e. along x (throws InputError otherwise); cg_body the centre of rotation.
  /// Evaluates through `residual` (whose limiter a steady solve may freeze).
  RotatingFrameResidual(solver::LimiterFreeze& residual, const Eigen::Vector3d& omega_body, const Eigen::Vector3d& cg_body);

  /// The mesh placement of the body-frame problem: R = I, ω_body, the CG fixed.
  const solver::RigidFrame& frame() const { return frame_; }
  /// r = f(U_b) − ω × (ρU)_b, u_body with body-axis momentum [n_cells].
  void evaluate(const solver::State& u_body, solver::State& r);
  solver::Residual& residual() { return residual_.residual(); }

 private:
  solver::LimiterFreeze& residual_;
  solver::RigidFrame frame_;
};

/// U = R U_b (momentum turned by R), the state in inertial components at attitude R.
solver::State rotate_momentum(const solver::State& u, const Eigen::Matrix3d& r);

/// Roll rate ω_body of p* at free-stream Mach M: p = 2p*M (t in D/c∞, V = M), ω = −p e_x.
Eigen::Vector3d roll_rate_omega(double p_star, double mach);

/// Converges the rolling flow at p* (α = 0) from u_body (body-axis momentum, in place;
/// the non-rolling steady state is a good start). Loads about ref.cg_body, also the centre
/// of rotation. `resume`: as for solve_steady.
SteadyResult solve_rotating_frame(solver::Residual& residual, solver::State& u_body, double p_star,
                                  const solver::LoadReference& ref, const SteadySettings& settings,
                                  const std::function<void(const SteadyIteration&)>& on_iteration = {},
                                  const PseudoTimeResume& resume = {});

}  // namespace dynstab::implicit
