// Implicit dual time stepping: BDF2 in physical time, implicit pseudo-time iterations inside
// each physical step (docs/design.md §4).
//
// With the mesh placed at the new time level by the motion (RigidFrame at t + Δt: R,
// ω_body, the CG), step n → n+1 solves for U^{n+1}
//   r*(U) = R(U; frame^{n+1}) − (a₀U + a₁Uⁿ + a₂Uⁿ⁻¹)/Δt = 0,
//   BDF2 (Δt constant):  a₀ = 3/2, a₁ = −2, a₂ = 1/2;  with ρ = Δtₙ/Δtₙ₋₁ in general
//   a₀ = (1 + 2ρ)/(1 + ρ), a₁ = −(1 + ρ), a₂ = ρ²/(1 + ρ);  BDF1: a₀ = 1, a₁ = −1, a₂ = 0,
// by the pseudo-time iterations of dynstab/implicit/steady.hpp with the extra diagonal
// a₀/Δt. The state keeps its momentum in inertial axes and the cell volumes are constant
// under rigid motion, so the backward differences need no volume terms and the rigid-motion
// GCL (Σ_f φ_s = 0, Eq. 2.19) keeps a uniform flow uniform to round-off.
// Inner iterations stop when the L2 density norm of r* has dropped by inner_drop from its
// first value (or below inner_floor, or below inner_rate_drop of the density's rate of
// change over the last step) and no watched load coefficient has moved by more than
// loads_tolerance over the last two iterations, or at max_inner.
// A restart from a steady state fills both time levels (start_from_steady): BDF2 from the
// first step. start() gives one level: the first step is BDF1.
// The physical step comes from the motion, not from the smallest cell: steps per period
// (harmonic pitch) or per degree of rotation (constant rates), physical_time_step().
#pragma once

#include <array>
#include <functional>

#include "dynstab/implicit/steady.hpp"

namespace dynstab::implicit {

struct DualTimeSettings {
  PseudoTimeSettings pseudo{.cfl_start = 50.0, .cfl_max = 1.0e4, .cfl_growth = 2.0, .max_change = 0.25, .lusgs = {}, .processes = {}};
  int min_inner = 2;              // inner iterations at least
  int max_inner = 50;             // inner iterations at most
  double inner_drop = 1.0e-2;     // density norm of r* relative to its first value
  double inner_floor = 1.0e-12;   // or below this (absolute, c∞/D)
  /// Or below this fraction of the density's rate of change over the last step,
  /// ‖ρⁿ − ρⁿ⁻¹‖/Δtₙ₋₁ (0: off): the solve's own scale once the extrapolated first guess is
  /// already close, where a drop relative to its first residual asks for more than the step needs.
  /// 0.1 takes CPRM's inner iterations on the level-1 Basic Finner from 26 to 6 per step,
  /// Cmq + Cmα̇ moving by 1e-5 (docs/performance.md, "Dual time: the inner iterations' scale").
  double inner_rate_drop = 0.1;
  double loads_tolerance = 1.0e-6;  // largest change of the watched coefficients between inner iterations
  /// The coefficients (CA, CY, CN, Cl, Cm, Cn) the loads criterion watches: a motion's run
  /// watches those its derivatives are made of (the others are not used).
  std::array<bool, 6> loads_watched{true, true, true, true, true, true};
  bool extrapolate = true;        // start the inner iterations from 2Uⁿ − Uⁿ⁻¹ (else Uⁿ)
};

/// What one physical step did.
struct DualTimeStep {
  int inner_iterations = 0;
  bool converged = false;       // the inner criteria were met before max_inner
  double residual_drop = 1.0;   // last density norm of r* / first
  double loads_change = 0.0;    // last change of the coefficients between inner iterations
  solver::Loads loads;          // of the new state
};

/// The mesh placement at time t (the motion's RigidFrame).
using FrameAt = std::function<solver::RigidFrame(double t)>;

class DualTimeIntegrator {
 public:
  DualTimeIntegrator(solver::Residual& residual, const solver::LoadReference& ref, DualTimeSettings settings = {});

  /// Both time levels Uⁿ = Uⁿ⁻¹ = u (a restart from a steady state): BDF2 from step one.
  void start_from_steady(const solver::State& u);
  /// Only Uⁿ = u known: the first step is BDF1, BDF2 after it.
  void start(const solver::State& u);
  /// Both levels from a checkpoint: Uⁿ = u, Uⁿ⁻¹ = u_previous and Δtₙ₋₁ = dt_previous
  /// (what previous_level() and previous_step() gave then; 0: as after start_from_steady).
  /// The steps that follow are those of the run that was never stopped, bit for bit.
  void resume(const solver::State& u, const solver::State& u_previous, double dt_previous);
  /// Uⁿ⁻¹ and Δtₙ₋₁ after the last step, for a checkpoint.
  const solver::State& previous_level() const { return unm1_; }
  double previous_step() const { return dt_prev_; }

  /// Advances u from t to t + dt with the mesh at t + dt placed by frame_new. u must be the
  /// state of the last start()/step(). Throws what the residual throws (BadStateError);
  /// u is then left at Uⁿ.
  DualTimeStep step(solver::State& u, double t, double dt, const solver::RigidFrame& frame_new);

  const DualTimeSettings& settings() const { return settings_; }
  long steps() const { return steps_; }
  long inner_iterations() const { return inner_total_; }
  std::size_t memory_bytes() const;

 private:
  solver::Residual& residual_;
  solver::LoadReference ref_;
  DualTimeSettings settings_;
  PseudoTimeIterator pseudo_;
  solver::State un_, unm1_;   // Uⁿ, Uⁿ⁻¹
  int levels_ = 0;            // time levels known (0: not started)
  double dt_prev_ = 0.0;      // Δtₙ₋₁
  long steps_ = 0, inner_total_ = 0;
};

/// Δt of a motion lasting `duration` with `steps` steps in each `period` (harmonic pitch:
/// the period 2π/ω; constant rate: the time to turn one degree, steps per degree), rounded
/// so that it divides the duration into whole steps. `n_steps` receives their number.
double physical_time_step(double duration, double period, double steps_per_period, long* n_steps = nullptr);

}  // namespace dynstab::implicit
