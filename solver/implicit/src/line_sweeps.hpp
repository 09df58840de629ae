// Line-implicit symmetric Gauss–Seidel sweeps of LU-SGS's first-order operator
// (dynstab/implicit/lusgs.hpp, line_aspect > 1). Internal to the implicit library.
//
// Everything is kept in line order (position p of CellLines::cells): a line's cells, their
// states and increments and the geometry of their faces are contiguous, so the sweep
// streams through memory as the point sweep does in cell order (in cell order a line's
// cells lie far apart, and a sweep that follows lines missed the cache at every cell: 6×
// the point sweep's time on level 1).
//
// Per line with cells c_0 … c_{m−1}, the operator restricted to the line is block
// tridiagonal: D_k I on the diagonal, L_k = ½[A_{k−1}(S_{k,k−1}) − βλ] and
// U_k = ½[A_{k+1}(S_{k,k+1}) − βλ] beside it. Its block Thomas factors
//   Ĝ_0 = D_0 I,   Ĝ_k = D_k I − L_k Ĝ_{k−1}⁻¹ U_{k−1}      (Ĝ_k⁻¹ kept, 25 doubles a cell)
// are made once per linearisation and pseudo-time step; a half-sweep then visits line after
// line: right-hand side V r minus the couplings off the line, y_k = Ĝ_k⁻¹(rhs_k − L_k y_{k−1}),
// x_k = y_k − Ĝ_k⁻¹ U_k x_{k+1} (L and U applied matrix-free).
#pragma once

#include <span>
#include <vector>

#include "dynstab/implicit/cell_lines.hpp"

namespace dynstab::implicit::detail {

class LineSweeps {
 public:
  /// Lines must cover every cell of mesh; blocks are runs of consecutive lines of about
  /// block_cells cells, swept concurrently (couplings between blocks from the last half-sweep).
  LineSweeps(const solver::FvMesh& mesh, CellLines lines, index_t block_cells);

  /// Takes the linearisation: q [n_cells × 6] the body-axis cell records (ρ, u, v, w, ρH, c),
  /// phi_s and lambda [n_faces] the grid volume flux and λ_f|S_f| per face.
  void linearise(std::span<const double> q, std::span<const double> phi_s, std::span<const double> lambda,
                 double beta, double gm1);
  /// Block Thomas factors with the scalar diagonal D [n_cells] (cell order).
  void factor(std::span<const double> diag);
  /// x [n_cells × 5] ≈ the solution for b [n_cells × 5] (both cell order, body axes) by
  /// `sweeps` symmetric line Gauss–Seidel sweeps from zero.
  void solve(std::span<const double> b, int sweeps, std::span<double> x);

  const CellLines& lines() const { return lines_; }
  std::size_t memory_bytes() const;

 private:
  void half_sweep(index_t block, bool forward, bool first);

  const solver::FvMesh& mesh_;
  CellLines lines_;
  double gm1_ = 0.4;
  std::vector<index_t> pos_of_cell_;        // [n_cells]
  std::vector<index_t> block_line_begin_;   // [n_blocks + 1]
  std::vector<double> q_;                   // [n × 6] cell records, line order
  std::vector<double> prev_geo_;            // [n × 5] face towards the previous cell of the
                                            // line, seen from p: S, φ_s, βλ|S|
  std::vector<index_t> coupling_offsets_;   // [n + 1] the couplings off the line, per position
  std::vector<index_t> coupling_pos_;       // neighbour's position
  std::vector<index_t> coupling_entry_;     // the face (cell_faces' signed convention, from p)
  std::vector<double> coupling_geo_;        // [× 5] S, φ_s, βλ|S| seen from p
  std::vector<double> diag_;                // [n] D, line order
  std::vector<double> ginv_;                // [n × 25] Ĝ⁻¹ (row major)
  std::vector<double> b_, x_, x_old_;       // [n × 5] line order
  std::vector<double> part_;                // [n × 5] couplings to the lines on the other
                                            // side, from the last half-sweep
};

}  // namespace dynstab::implicit::detail
