// Matrix-free LU-SGS smoother (Yoon & Jameson, AIAA J. 26(9), 1988) on a first-order
// Jacobian of the finite-volume Euler residual, on a rigidly moving mesh: the residual's own
// central-upwind flux (LuSgsOperator below, the default) or the Rusanov split.
//
// The implicit pseudo-time step of cell i solves, approximately,
//   [V_i(1/Δτ_i + a) + ∂R_i/∂U] ΔU = V_i r_i,      r = dU/dt of the solver's residual
// (the second-order residual on the right, a first-order operator on the left: defect
// correction; a = 3/(2Δt) in BDF2 dual time, 0 when steady). The Rusanov operator is that of
// the first-order flux split about the face's spectral radius λ_f|S_f| (β ≥ 1, Yoon–Jameson's ω):
//   F_f ≈ ½[F(U_i)·S_ij + F(U_j)·S_ij] − ½βλ_f|S_f| (U_j − U_i),   S_ij out of cell i,
// F(U)·S the ALE Euler flux through the moving face (volume flux θ = U·S − φ_s, paper
// Eqs. 2.16–2.18). Since Σ_f S_f = 0 and Σ_f φ_s,f = 0 for every closed cell (the
// rigid-motion GCL, Eq. 2.19), the diagonal is the scalar
//   D_i = V_i(1/Δτ_i + a) + ½β Σ_f λ_f|S_f|       (boundary faces: a ghost with ΔU = 0,
//                                                  the diagonal, approximate linearisation)
// and the off-diagonal block of neighbour j is ½[A_j(S_ij) − βλ_f|S_f| I], applied
// matrix-free as the exact Jacobian-vector product A_j ΔU_j of the flux (no 5×5 stored).
// Cells are swept in their order (FvMesh renumbers them by reverse Cuthill–McKee):
//   forward   ΔU*_i = D_i⁻¹ [V_i r_i − Σ_{j<i} ½(A_j − βλ) ΔU*_j]
//   backward  ΔU_i  = ΔU*_i − D_i⁻¹ Σ_{j>i} ½(A_j − βλ) ΔU_j
// (one symmetric Gauss–Seidel sweep; more sweeps iterate the same splitting). λ_f|S_f| is
// max over the two cells of |U·S − φ_s| + c|S| (frozen, first order). Cells are swept in
// fixed blocks of consecutive cells, one block per task, the couplings between blocks taken
// from the previous sweep: the result does not depend on the number of threads.
//
// Line-implicit variant (line_aspect > 1, dynstab/implicit/cell_lines.hpp): the cells are
// grouped into lines along their strongest couplings and each sweep visits line after line,
// solving the line's block-tridiagonal part of the same operator exactly (block Thomas on
// the 5×5 blocks, the couplings off the line taken as in the point sweep); lines of one
// cell are the point sweep. Blocks are runs of consecutive lines of about block_cells cells.
//
// The operator works in body axes (the metrics' axes): the right-hand side's momentum is
// turned by Rᵀ, the update back by R; a rotation of the unknowns leaves the scalar diagonal
// and the flux Jacobian's form unchanged.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "dynstab/implicit/cell_lines.hpp"
#include "dynstab/solver/config.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/processes.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::implicit {

using solver::index_t;

/// The first-order flux the operator linearises (solver::LuSgsOperator). rusanov: the split about the face's spectral
/// radius, every wave dissipated at the fastest one's speed (scalar diagonal, above).
/// central_upwind: the residual's own first-order KNP flux (Eqs. 2.6–2.10) with its wave
/// speeds a± of the two cells frozen, F_f = α F(U_i) + (1 − α) F(U_j) + ω (U_j − U_i),
/// α = a+/(a+ − a−), ω = a+a−/(a+ − a−), whose linearisation dissipates each wave at
/// a+(λ − a−)/(a+ − a−): the acoustic waves at their own speeds below M 1, where the
/// Rusanov split adds |u| to the one running upstream. Its diagonal is the 5×5 block
///   D_i = V_i(1/Δτ_i + a) I + Σ_f [α_f A_i(S_f) − ω_f I]     (boundary faces as Rusanov's)
/// (one flux Jacobian, solved in closed form), the off-diagonal block (1 − α_f) A_j(S_f) + ω_f I;
/// point sweeps only.
using solver::LuSgsOperator;

struct LuSgsSettings {
  int sweeps = 2;              // symmetric (forward + backward) sweeps per solve, ≥ 1
  double dissipation = 1.0;    // β ≥ 1 of the Rusanov split (diagonal dominance needs β ≥ 1)
  LuSgsOperator op = LuSgsOperator::central_upwind;  // the solver's default (config.hpp)
  // Cells per block (blocks run concurrently; fixed size, so results are independent of
  // the thread count; the solver config's default, see there).
  index_t block_cells = static_cast<index_t>(solver::default_lusgs_block_cells);
  // 0: point sweeps. > 1: line-implicit sweeps along the lines of cells whose largest face
  // is at least this many times their smallest (dynstab/implicit/cell_lines.hpp).
  double line_aspect = 0.0;
};

/// The [solver] table's smoother keys (lusgs_block_cells: 0 one block; lusgs_line_aspect)
/// for a mesh of n_cells; every implicit solve of a case uses them (steady start, dual time,
/// time-spectral, rotating frame).
LuSgsSettings lusgs_settings(const solver::SolverConfig& config, index_t n_cells);

namespace detail {
class LineSweeps;
}

class LuSgs {
 public:
  LuSgs(const solver::FvMesh& mesh, solver::Gas gas, LuSgsSettings settings = {});
  ~LuSgs();
  LuSgs(LuSgs&&) noexcept;

  /// Linearises the operator at state u (momentum in inertial axes) on the mesh placed by
  /// frame: body-axis state, face spectral radii, their sum per cell. u must be a valid
  /// state (ρ > 0, p > 0; the residual checks it first).
  void linearise(const solver::State& u, const solver::RigidFrame& frame);

  /// Σ_f λ_f|S_f| per cell from the last linearise() [n_cells], D²c∞.
  std::span<const double> wave_sum() const { return wave_sum_; }

  /// du ≈ ΔU solving [V_c(inv_dtau_c + a) + ½βΣλ|S| + off-diagonal] ΔU = V_c r_c: r in
  /// the residual's dU/dt form, du the increment of the conservative state, both with
  /// momentum in inertial axes [n_cells]; inv_dtau [n_cells] and a ≥ 0 in c∞/D.
  void solve(const solver::State& r, std::span<const double> inv_dtau, double a, solver::State& du);

  const LuSgsSettings& settings() const { return settings_; }
  /// A solve split over processes (point sweeps): each sweeps its own cells; its halo cells
  /// take the increments their owners had at the start of each half-sweep, as the cells of
  /// another block do (block Jacobi across processes), and after the last half-sweep their
  /// owners' final ones. Throws InputError for the line-implicit variant.
  void split_over(const solver::Processes& processes);
  /// The lines of the line-implicit variant (none without it).
  const CellLines& lines() const;
  std::size_t memory_bytes() const;

 private:
  void half_sweep(index_t block, bool forward, bool first);

  const solver::FvMesh& mesh_;
  solver::Gas gas_;
  LuSgsSettings settings_;
  Eigen::Matrix3d r_ = Eigen::Matrix3d::Identity();  // body → inertial of the last linearise
  static constexpr std::size_t n_rec = 6;
  std::vector<double> q_;         // [n_cells × 6] body axes: ρ, u, v, w, ρH = ρE + p, c
  std::vector<double> phi_s_;     // [n_interior_faces] grid volume flux φ_s (0 when fixed)
  std::vector<double> lambda_;    // [n_interior_faces] λ_f|S_f|
  std::vector<double> wave_sum_;  // [n_cells] Σ_f λ_f|S_f| (interior and boundary)
  std::vector<double> diag_;      // [n_cells] D_c of the current solve
  // central_upwind: a± per interior face (S from owner to neighbour) and S̃, φ̃, σ per cell
  // ([n_cells × 5]: the diagonal block A_c(S̃, φ̃) + σI).
  std::vector<double> a_plus_, a_minus_;
  std::vector<double> cell_sum_;
  std::vector<double> x_;         // [n_cells × 5] ΔU, body axes
  std::vector<double> x_old_;     // [n_cells × 5] ΔU at the start of the half-sweep (the
                                  // values other blocks see)
  std::vector<double> part_;      // [n_cells × 5] V r minus the off-diagonal terms of the
                                  // other triangle, from the previous half-sweep
  std::vector<double> b_;         // [n_cells × 5] V r, body axes
  // Split over processes: the halo's increments from their owners; 1 for own cells.
  std::function<void(std::span<double>, std::size_t)> exchange_;
  const std::vector<char>* own_ = nullptr;
  // Line-implicit variant (null without it); its factors are made with these 1/Δτ and a.
  std::unique_ptr<detail::LineSweeps> lines_;
  std::vector<double> factored_inv_dtau_;
  double factored_a_ = 0.0;
  bool factored_ = false;
};

}  // namespace dynstab::implicit
