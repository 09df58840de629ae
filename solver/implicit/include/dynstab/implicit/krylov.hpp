// Matrix-free, right-preconditioned GMRES on solution-sized vectors (the
// Newton–Krylov variant of the implicit smoother, docs/design.md §4).
//
// Solves A x = b for x = P⁻¹y, building the Krylov space of A P⁻¹ from v₀ = b/‖b‖ by
// Arnoldi with modified Gram–Schmidt and minimising ‖b − A x‖₂ over it with Givens
// rotations (Saad & Schultz, SIAM J. Sci. Stat. Comput. 7(3), 1986). No restart: at most
// `vectors` products with A, then one more application of P⁻¹ to assemble x. The inner
// product is the plain sum over cells and the five conservative variables (the variables are
// O(1) in the solver's units, ρ∞ = 1, c∞ = 1).
//
// Used by PseudoTimeIterator (steady.hpp) with A = 1/Δτ − ∂r/∂u by finite differences of
// the right-hand side and P⁻¹ = the LU-SGS solve: a Newton–Krylov step, faster to the same
// steady state, which also converges where the LU-SGS iteration amplifies a mode (the
// blocked sweep on the level-2 base wake, docs/performance.md "LU-SGS blocks").
#pragma once

#include <functional>
#include <vector>

#include "dynstab/solver/state.hpp"

namespace dynstab::implicit {

/// y = op(x), both [n_cells] conservative vectors.
using StateOperator = std::function<void(const solver::State& x, solver::State& y)>;

struct KrylovResult {
  int iterations = 0;               // products with A
  double relative_residual = 1.0;   // ‖b − A x‖ / ‖b‖ (the Arnoldi estimate)
};

/// Σ over cells and variables of a·b.
double dot(const solver::State& a, const solver::State& b);

class Gmres {
 public:
  /// Room for `vectors` ≥ 1 Krylov vectors of n_cells cells ((vectors + 2) states).
  Gmres(solver::index_t n_cells, int vectors);

  /// x ≈ A⁻¹ b, stopping once the residual estimate is ≤ tolerance·‖b‖ or the space is
  /// full; x = 0 when b = 0.
  KrylovResult solve(const StateOperator& a, const StateOperator& precondition, const solver::State& b,
                     solver::State& x, double tolerance);

  int vectors() const { return static_cast<int>(basis_.size()) - 1; }
  /// The inner product of the solve (default: dot() over this process's cells); a solve
  /// split over processes takes the sum over their own cells (solver::Processes::dot).
  void set_dot(std::function<double(const solver::State&, const solver::State&)> inner) { dot_ = std::move(inner); }
  std::size_t memory_bytes() const;

 private:
  double inner(const solver::State& a, const solver::State& b) const { return dot_ ? dot_(a, b) : dot(a, b); }
  std::vector<solver::State> basis_;  // v₀ .. v_m
  solver::State z_, w_;
  std::function<double(const solver::State&, const solver::State&)> dot_;
};

}  // namespace dynstab::implicit
