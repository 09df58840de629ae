// The frozen scheme's own Jacobian as the Newton–Krylov preconditioner (issue 7: the level-2
// steady stall, docs/fast_paths.md "ILU of the frozen Jacobian").
//
// With its limiter frozen (solver::Residual::freeze_limiter) the second-order residual of a
// cell depends only on the cell and its face neighbours: the face values are
// Ψ_P + (1 − w)ψ_P(Ψ_N − Ψ_P) and Ψ_N − wψ_N(Ψ_N − Ψ_P) with ψ fixed (paper Eqs. 2.11–2.12
// without gradients). Its Jacobian J = ∂r/∂u therefore has the sparsity of the first-order
// operator, 5×5 blocks on the diagonal and per cell face, and is found exactly (to the
// finite-difference error) by perturbing at once all cells of one colour of a distance-2
// colouring (no two within two faces of each other, so that their columns touch disjoint
// rows): colours × 5 residual evaluations (Curtis, Powell & Reid 1974). The preconditioner is
// the block ILU(0) of M = diag(1/Δτ) − J in the solver's cell order,
//   M ≈ (D̃ + L) D̃⁻¹ (D̃ + U),   D̃_i = M_ii − Σ_{k < i} M_ik D̃_k⁻¹ M_ki,
// L, U the strict lower and upper blocks of M (on a mesh of hexahedra no two face
// neighbours of a cell are face neighbours, so ILU(0) changes the diagonal only). Unlike
// LU-SGS on the first-order operator it keeps the second-order scheme's small dissipation:
// in the long, thin cells of the far wake the first-order operator's cross-stream dissipation
// dwarfs the streamwise convection that the second-order operator is made of.
#pragma once

#include <span>
#include <vector>

#include "dynstab/implicit/steady.hpp"

namespace dynstab::implicit {

class FrozenJacobianIlu {
 public:
  explicit FrozenJacobianIlu(const solver::FvMesh& mesh);

  /// Colours of the distance-2 colouring (residual evaluations per variable).
  int colours() const { return n_colours_; }

  /// J = ∂r/∂u at u by coloured finite differences, r0 = r(u); the step of variable k is
  /// perturbation·(1 + rms u_k). rhs must be compact (the residual with its limiter frozen)
  /// for J to be r's Jacobian; any other rhs still gives a preconditioner.
  void assemble(const solver::State& u, const solver::State& r0, const PseudoRhs& rhs, double perturbation);
  bool assembled() const { return !diag_.empty(); }

  /// The block ILU(0) of M = diag(inv_dtau) − J + σ D₁ [inv_dtau: n_cells, c∞/D] (a
  /// dual-time source is in rhs, hence in J), D₁ the first-order scheme's scalar
  /// dissipation Σ_f ½λ_f|S_f|(U_i − U_j)/V_i with face_waves = λ_f|S_f| [n_faces] (none
  /// when empty or σ = 0): it moves M towards the first-order operator, whose ILU is stable.
  void factorise(std::span<const double> inv_dtau, std::span<const double> face_waves = {}, double sigma = 0.0);

  /// z = (D̃ + U)⁻¹ D̃ (D̃ + L)⁻¹ v ≈ M⁻¹ v.
  void solve(const solver::State& v, solver::State& z) const;

  /// y = M z with the assembled J and the last factorise's diagonal (for tests).
  void multiply(const solver::State& z, solver::State& y) const;

  std::size_t memory_bytes() const {
    return (diag_.capacity() + off_.capacity() + inv_.capacity() + shift_.capacity() + extra_.capacity()) *
           sizeof(double);
  }

 private:
  const solver::FvMesh& mesh_;
  std::vector<int> colour_;                 // [n_cells]
  int n_colours_ = 0;
  std::vector<solver::index_t> twin_;       // [cell_faces entries] the entry of the same face seen from across
  std::vector<double> diag_;                // [n_cells × 25] −J_ii (row major)
  std::vector<double> off_;                 // [entries × 25] −J_ij, j across the entry (0 for boundary entries)
  std::vector<double> inv_;                 // [n_cells × 25] D̃_i⁻¹
  std::vector<double> shift_;               // [n_cells] inv_dtau (+ σ Σ½λ|S|/V) of the factorisation
  std::vector<double> extra_;               // [entries] −σ½λ|S|/V_i of the dissipation (empty: none)
};

}  // namespace dynstab::implicit
