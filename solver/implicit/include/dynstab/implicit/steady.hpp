// Implicit pseudo-time iterations and the implicit steady solver (docs/design.md §4, §8).
//
// One pseudo-time iteration on r(u) (the solver's second-order residual, dU/dt form, or any
// right-hand side with the same Jacobian structure: the dual-time and rotating-frame ones):
//   1. r = r(u)                                   (defect: second order)
//   2. linearise LU-SGS at u, Δτ_c = cfl·2V_c/Σ_f λ_f|S_f| (local pseudo-time steps, the
//      solver's Courant number convention)
//   3. [V(1/Δτ + a) + J₁] ΔU = V r by LU-SGS      (J₁ first order, a = 3/(2Δt) in dual time)
//   4. u ← u + θ_c ΔU, θ_c ≤ 1 the largest factor with |Δρ|/ρ, |Δp|/p ≤ max_change
//      (local under-relaxation; Δp linearised)
//   5. cfl ← min(cfl_max, growth·cfl)             (the CFL ramp)
// A step that still leaves a cell with ρ ≤ 0 or p ≤ 0 is undone and retried at a quarter
// of the Courant number.
//
// The steady solver iterates in the run loop (dynstab/solver/run_loop.hpp) until the L2
// density residual has dropped by residual_drop from its first value and no load
// coefficient has changed by more than loads_tolerance over the last loads_window
// iterations (both needed), or max_iterations.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "dynstab/implicit/krylov.hpp"
#include "dynstab/implicit/lusgs.hpp"
#include "dynstab/solver/limiter_freeze.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/processes.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/steady.hpp"

namespace dynstab::implicit {

/// What the processes of a solve split over several (dynstab/distributed) agree on
/// (dynstab/solver/processes.hpp). Empty: one process, the local values.
using ProcessSums = solver::Processes;

struct PseudoTimeSettings {
  double cfl_start = 5.0;     // Courant number of the first iteration
  double cfl_max = 1.0e4;     // ramp ceiling
  double cfl_growth = 1.25;   // factor per successful iteration (1: no ramp)
  double max_change = 0.25;   // largest relative change of ρ and p per cell and iteration
  LuSgsSettings lusgs;
  ProcessSums processes;      // a solve over several processes (empty: one)
};

/// Newton–Krylov variant of step 3: ΔU from right-preconditioned GMRES (krylov.hpp) on
///   (1/Δτ − ∂r/∂u) ΔU = r(u),   (∂r/∂u) z ≈ [r(u + εz) − r(u)]/ε,   P⁻¹ = the LU-SGS solve,
/// ε = 1e-7 (1 + rms u)/rms z. The finite differences need a differentiable r: the
/// solver's residual with its limiter frozen (solver::LimiterFreeze).
struct NewtonKrylovSettings {
  int vectors = 0;        // Krylov vectors (products with the Jacobian) per iteration; 0: off
  double forcing = 0.1;   // GMRES stops at this relative linear residual
  // Finite-difference step of the Jacobian products: ε·z has rms perturbation·(1 + rms u).
  double perturbation = 1e-7;
};
/// Throws InputError unless vectors ≥ 0, 0 < forcing < 1 and 0 < perturbation ≤ 1e-3.
void check(const NewtonKrylovSettings& nk);

/// Seconds spent in each step of the iterations, summed over calls.
struct PseudoTimeTimings {
  double rhs = 0, linearise = 0, solve = 0, update = 0;
  long iterations = 0;
  double total() const { return rhs + linearise + solve + update; }
};

/// r(u): the right-hand side driven to zero, per unit volume with momentum in inertial
/// axes (solver::Residual::evaluate's dU/dt form) [n_cells].
using PseudoRhs = std::function<void(const solver::State& u, solver::State& r)>;

class PseudoTimeIterator {
 public:
  PseudoTimeIterator(const solver::FvMesh& mesh, solver::Gas gas, PseudoTimeSettings settings = {});

  /// One iteration (steps 1–5 of the header) on the mesh placed by `frame` (the frame the
  /// Jacobian's grid fluxes come from), with extra diagonal a ≥ 0 (c∞/D). Returns the L2
  /// norms of r(u) before the update (solver::residual_norms); r(u) is left in residual().
  /// Throws what rhs throws, and solver::BadStateError when no Courant number above
  /// 1e-6·cfl_start gives a valid state.
  std::array<double, 5> iterate(solver::State& u, const solver::RigidFrame& frame, const PseudoRhs& rhs, double a);

  double cfl() const { return cfl_; }
  void set_cfl(double cfl) { cfl_ = cfl; }
  /// From the next iteration on, step 3 by Newton–Krylov (vectors > 0) or LU-SGS alone (0).
  void set_newton_krylov(NewtonKrylovSettings nk);
  bool newton_krylov() const { return gmres_ != nullptr; }
  /// The GMRES solve of the last Newton–Krylov iteration.
  const KrylovResult& last_krylov() const { return last_krylov_; }
  const solver::State& residual() const { return r_; }
  const PseudoTimeSettings& settings() const { return settings_; }
  const solver::FvMesh& mesh() const { return mesh_; }
  const PseudoTimeTimings& timings() const { return timings_; }
  LuSgs& smoother() { return lusgs_; }
  std::size_t memory_bytes() const {
    return lusgs_.memory_bytes() + r_.memory_bytes() + du_.memory_bytes() +
           (gmres_ ? gmres_->memory_bytes() + u_eps_.memory_bytes() + r_eps_.memory_bytes() : 0);
  }

 private:
  void newton_krylov_solve(const solver::State& u, const PseudoRhs& rhs, double a);

  const solver::FvMesh& mesh_;
  solver::Gas gas_;
  PseudoTimeSettings settings_;
  LuSgs lusgs_;
  double cfl_;
  solver::State r_, du_;
  std::vector<double> inv_dtau_;  // [n_cells]
  std::vector<double> theta_;     // [n_cells] under-relaxation factor of the update
  PseudoTimeTimings timings_;
  NewtonKrylovSettings nk_;
  std::unique_ptr<Gmres> gmres_;  // set: Newton–Krylov
  solver::State u_eps_, r_eps_;   // u + εz and r(u + εz)
  KrylovResult last_krylov_;
};

struct SteadySettings {
  PseudoTimeSettings pseudo;
  int max_iterations = 1000;
  double residual_drop = 1.0e-6;   // L2 density residual relative to the reference
  double residual_reference = 0.0; // > 0: the reference norm (e.g. first_residual of the
                                   // steady solve a restart starts from); 0: the first
                                   // iteration's norm
  double loads_tolerance = 1.0e-6; // largest change of CA..Cn over the last loads_window
  int loads_window = 10;           // iterations
  // The coefficients (CA, CY, CN, Cl, Cm, Cn) the loads criterion watches: all by default;
  // a derivative may watch only its own (Cl for Clp: on level 2 at α 0 the base wake
  // keeps CA moving by 1e-3 while Cl is steady to 1.5e-7, docs/performance.md).
  std::array<bool, 6> loads_watched{true, true, true, true, true, true};
  double freeze_limiter_drop = 0.0;  // > 0: freeze the limiter (solver::LimiterFreeze)
                                     // once the density residual has
                                     // dropped by this much, to converge past the limit
                                     // cycle of its switching; released on return
  // Newton–Krylov (newton_krylov.vectors > 0): the iterations switch to it once the density
  // residual has dropped by newton_krylov_drop or after newton_krylov_after iterations,
  // whichever comes first, freezing the limiter then (the finite-difference Jacobian needs
  // a differentiable residual). Faster to the same state, and it converges where the LU-SGS
  // iteration amplifies a mode (the blocked sweep on the level-2 base wake at α 0,
  // docs/performance.md "LU-SGS blocks").
  NewtonKrylovSettings newton_krylov;
  double newton_krylov_drop = 1.0e-3;
  int newton_krylov_after = 100;
};

/// What on_iteration sees after each iteration (and its residual before the update).
struct SteadyIteration {
  int iteration = 0;                  // 1-based
  double cfl = 0.0;                   // Courant number used
  std::array<double, 5> residual{};   // L2 norms of r(u) before the update
  double residual_drop = 1.0;         // density norm / first density norm
  double loads_change = 0.0;          // max - min of any coefficient over the window
  solver::Coefficients coefficients{};  // after the update
  KrylovResult krylov;                // the GMRES solve (iterations 0: an LU-SGS iteration)
};

struct SteadyResult {
  int iterations = 0;
  bool converged = false;
  double first_residual = 0.0;  // L2 density norm of the first iteration
  double residual_drop = 1.0;
  double loads_change = 0.0;
  int limiter_frozen_at = 0;  // iteration after which the limiter was frozen (0: never)
  int newton_krylov_from = 0;  // first Newton–Krylov iteration (0: none)
  long krylov_iterations = 0;  // products with the Jacobian, summed
  solver::Loads loads;   // of the final state
  double wall_s = 0.0;
  PseudoTimeTimings timings;
};

/// Where a solve's pseudo-time iterations stand after an iteration: with the states, all a
/// solve needs to go on as if it had never stopped (the LU-SGS operator is linearised anew
/// every iteration and keeps nothing).
struct PseudoTimeProgress {
  int iteration = 0;            // iterations done
  double cfl = 0.0;             // Courant number of the next iteration (the CFL ramp)
  double first_residual = 0.0;  // density norm of the first iteration
  // The convergence windows of loads, oldest first: one, or one per time-spectral instance.
  std::vector<std::vector<solver::Coefficients>> windows;
};

/// A solve that can stop and go on later. `from` (set): continue the iterations of an
/// earlier solve of the same problem, whose states the caller has put in place. `after`
/// (set): called after every iteration the solve goes on from (not the one that converges,
/// nor the last), to save a checkpoint or to stop by throwing. Both need the limiter live:
/// an InputError with freeze_limiter_drop or Newton-Krylov set.
struct PseudoTimeResume {
  const PseudoTimeProgress* from = nullptr;
  std::function<void(const PseudoTimeProgress&)> after;
};

/// Converges u (in place) to a steady state of residual on the mesh fixed at `frame`
/// (the steady start of a motion at its initial attitude). Loads about ref. The limiter is
/// live again on return.
SteadyResult solve_steady(solver::Residual& residual, solver::State& u, const solver::RigidFrame& frame,
                          const solver::LoadReference& ref, const SteadySettings& settings,
                          const std::function<void(const SteadyIteration&)>& on_iteration = {});
/// The same through a limiter the caller may also freeze (e.g. from on_iteration).
SteadyResult solve_steady(solver::LimiterFreeze& residual, solver::State& u, const solver::RigidFrame& frame,
                          const solver::LoadReference& ref, const SteadySettings& settings,
                          const std::function<void(const SteadyIteration&)>& on_iteration = {});

/// The same for any right-hand side with the residual's Jacobian structure (e.g. the
/// rotating-frame residual); `frame` places the mesh for the Jacobian's grid fluxes.
/// `limiter` (optional) is the limiter of the residual rhs evaluates, which
/// settings.freeze_limiter_drop or the Newton–Krylov switch freezes (an InputError if either
/// is set without one).
SteadyResult solve_steady(const solver::FvMesh& mesh, const solver::FreeStream& free_stream, const PseudoRhs& rhs,
                          solver::State& u, const solver::RigidFrame& frame, const solver::LoadReference& ref,
                          const SteadySettings& settings,
                          const std::function<void(const SteadyIteration&)>& on_iteration = {},
                          solver::LimiterFreeze* limiter = nullptr, const PseudoTimeResume& resume = {});

/// When the solver stage's iterations switch to Newton–Krylov (SteadySettings' rule): once
/// the density residual of the loop has dropped by `drop` from its first value or after
/// `after` iterations; `freeze`: freeze the residual's limiter then.
struct NewtonKrylovSwitch {
  NewtonKrylovSettings settings;  // vectors 0: never
  double drop = 1.0e-3;
  long after = 100;
  bool freeze = true;
};

/// The solver stage's steady loop (dynstab/solver/steady.hpp) with these iterations in
/// place of its explicit step ([solver] steady_method = "implicit"): one pseudo-time
/// iteration per step of the loop, reusing the R(u) the loop has just evaluated; Newton–
/// Krylov iterations from the switch on (the switch takes effect at the next step, whose
/// evaluation at the new state records a frozen limiter). Its checkpoint fields keep the
/// CFL ramp, the iteration count and the switch, so that a resumed solve goes on exactly.
solver::SteadyUpdate steady_update(const solver::FvMesh& mesh, solver::Gas gas, PseudoTimeSettings settings = {},
                                   NewtonKrylovSwitch newton_krylov = {});

}  // namespace dynstab::implicit
