// A prescribed-motion run on the rigidly moving mesh (paper §2.4, Chapter 3; docs/design.md §4–5),
// by one of the methods of dynstab/implicit/method.hpp:
//
//   explicit        Starting from the converged steady state at the motion's initial
//                   attitude, step k is at t = k·Δt (step 0 is the initial state). At every
//                   stage time τ of the integrator the residual sees the frame of the motion
//                   at τ: R(τ), ω_body(τ), the CG fixed in the inertial frame (RigidFrame,
//                   Eqs. 2.16–2.19). Δt is fixed for the run and divides the motion's
//                   duration into whole steps: either the case's Δt, or the smallest CFL time
//                   step over attitudes sampled along the motion (grid speeds raise the wave
//                   speeds relative to the faces), rounded down to divide the duration.
//   dual_time       BDF2 implicit steps (dynstab/implicit/dual_time.hpp) of
//                   steps_per_period per pitch period (harmonic pitch) or steps_per_degree
//                   per degree of rotation (constant rates); the same history and frames.
//   time_spectral   the periodic response of a harmonic pitch from `instances` coupled
//                   instances over one period (time_spectral.hpp). forces.csv holds the
//                   instances' trigonometric interpolant — the time-spectral solution is
//                   that truncated Fourier series — sampled 64 times per period over the
//                   motion's periods; instances.csv holds the instances themselves, and the
//                   solution frames are the instances.
//   rotating_frame  constant roll rate at α = 0: one steady solve in the rolling body frame
//                   (rotating_frame.hpp). The flow is steady in the body frame, so every
//                   body-axis coefficient is constant: forces.csv has that row at one
//                   attitude per degree of the motion's roll; the solution is one frame, at
//                   the initial attitude (any other frame would be the same field turned).
// Outputs per run: the load history (forces.csv, dynstab/load_history.hpp: every step,
// α, φ, p*, q*, r* and the six coefficients about the CG, total and per wall patch) and a
// CGNS time series of solution frames (dynstab/solution_series.hpp): `frames` + 1 of a
// time-marching run, the instances of a time-spectral one, one of a rotating frame.
// Every method can save checkpoints and resume from them (RunOutputs::checkpoint): a resumed
// run writes the same forces.csv (instances.csv) and frames as one that was never stopped.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <array>
#include <functional>
#include <optional>

#include "dynstab/implicit/lusgs.hpp"
#include "dynstab/implicit/method.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/motion.hpp"
#include "dynstab/solution_series.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/processes.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::motion {

/// The residual's frame for an attitude of the body rotating about `cg_body` (fixed in the
/// inertial frame): R, ω_body from the attitude, v_cg = 0.
solver::RigidFrame rigid_frame(const Attitude& attitude, const Eigen::Vector3d& cg_body);
/// The body held still at the attitude's R (ω = 0): the frame of the steady solution a
/// motion starts from (a harmonic pitch starts at its largest rate, which the steady
/// state does not have).
solver::RigidFrame static_frame(const Attitude& attitude, const Eigen::Vector3d& cg_body);

struct RunSettings {
  implicit::Method method = implicit::Method::explicit_time;
  // explicit
  solver::TimeScheme time_scheme = solver::TimeScheme::euler;  // the paper's scheme
  double cfl = 0.5;        // Courant number of Δt when time_step = 0
  double time_step = 0.0;  // Δt in D/c∞ (> 0: used, rounded to divide the duration)
  int frames = 8;          // time marching: solution frames written besides step 0 (0: no solution file)
  int cfl_samples = 32;    // attitudes sampled along the motion for the CFL Δt
  long max_steps = 0;      // > 0: stop after this many steps (tests, benchmarks)
  // dual_time: the physical step from the motion, not from the smallest cell
  double steps_per_period = 100.0;  // harmonic pitch
  double steps_per_degree = 1.0;    // constant pitch or roll rate
  int max_inner = 50;               // inner iterations per step at most
  double inner_rate_drop = implicit::DualTimeSettings{}.inner_rate_drop;  // or below this of ‖Δρ‖/Δt
  // dual_time, time_spectral and rotating_frame: the pseudo-time iterations' smoother
  implicit::LuSgsSettings lusgs;
  // time_spectral
  int instances = 5;                // N, odd, ≥ 3
  // time_spectral and rotating_frame: the pseudo-time iterations
  int max_iterations = 1000;
  // Both start from a converged steady state, whose residual is already small: the drop
  // relative to the first iteration levels off early on fine meshes (the wakes), so the
  // loads are the main criterion.
  double residual_drop = 1.0e-2;    // density residual relative to the first iteration ...
  double loads_tolerance = 1.0e-5;  // ... and loads steady to this over 20 iterations
  // With RunOutputs::checkpoint: after a step (explicit, dual_time) or pseudo-time iteration
  // (time_spectral, rotating_frame), save a checkpoint when this much wall time has passed
  // since the start or the last one (0: never)
  double checkpoint_interval_s = 0.0;
  // Asked after every step (explicit, dual_time) or pseudo-time iteration (time_spectral,
  // rotating_frame); when it returns true the run saves a checkpoint (with
  // RunOutputs::checkpoint) and throws StoppedError (empty: never)
  std::function<bool()> stop_requested;
  // A run split over several processes (dynstab/solver/processes.hpp; with its whole mesh,
  // gather and part_of): every process calls run_motion on its part, the writer writes the
  // outputs, every process reads the checkpoint. Every method.
  solver::Processes processes;
};

struct RunOutputs {
  std::filesystem::path forces_csv;     // empty: not written
  std::filesystem::path solution_cgns;  // empty: not written (needs the mesh)
  const mesh::UnstructuredMesh* mesh = nullptr;  // the mesh the FvMesh was built from
  // Fields of the solution frames: with `dimensional`, those of the steady solution.cgns
  // (solver::flow_fields: SI Density, VelocityX/Y/Z, Pressure, Temperature, Mach) with the
  // velocity in inertial axes, the axes of the moved coordinates; without, non-dimensional
  // Density, VelocityX/Y/Z (inertial), Pressure, Mach.
  std::optional<solver::Dimensional> dimensional;
  // The frames' arrays (fields, moved coordinates): frames are for viewing, the
  // checkpoints keep the state bit for bit.
  FieldPrecision field_precision = FieldPrecision::real_single;
  // Restart after an interruption: the checkpoint file (empty: none) and the caller's
  // fingerprint of what the run starts from (mesh, steady state, settings). A time-marching
  // run finding a checkpoint of the same run (tag, method, Δt, steps, cell count) continues
  // from its step, with forces.csv and the time series kept up to it; a time-spectral or
  // rotating-frame one (tag, method, instances, cell count, iteration settings) continues its
  // pseudo-time iterations from the saved states, CFL ramp and loads windows. Otherwise the
  // run starts afresh (RunStats::resume_note says why). The file is removed when the run
  // completes.
  std::filesystem::path checkpoint;
  std::string checkpoint_tag;
};

/// What on_step sees after every step (and for step 0).
struct StepRecord {
  long step = 0;
  double time = 0.0;
  const Attitude* attitude = nullptr;
  const solver::Loads* loads = nullptr;
  const solver::State* state = nullptr;
  int inner_iterations = 0;  // dual time: inner iterations of this step
};

/// What on_iteration sees after each pseudo-time iteration of the time-spectral and
/// rotating-frame solves.
struct IterationRecord {
  int iteration = 0;
  int max_iterations = 0;
  double residual_drop = 1.0;  // density residual / first
  double loads_change = 0.0;   // spread of the coefficients over the convergence window
  solver::Coefficients coefficients{};  // CA..Cn (time-spectral: of the first instance)
  std::array<double, 5> residual{};     // L2 norm per equation (time-spectral: rms over the instances)
  double cfl = 0.0;                     // Courant number of the iteration
};

struct RunStats {
  implicit::Method method = implicit::Method::explicit_time;
  long steps = 0;             // steps taken (time-spectral, rotating frame: iterations)
  long steps_planned = 0;     // steps of the whole motion
  double dt = 0.0;            // Δt, D/c∞
  double max_courant = 0.0;   // largest Courant number met (Δt / Δt at Courant 1)
  double wall_s = 0.0;        // whole loop
  double step_s = 0.0;        // time steps only (residuals + update), without loads and output
  double output_s = 0.0;      // loads, history and solution frames
  long inner_iterations = 0;  // dual time: inner iterations of all steps
  long unconverged_steps = 0; // dual time: steps that stopped at max_inner
  bool converged = true;      // time-spectral, rotating frame: the solve converged
  long resumed_from_step = -1;  // ≥ 0: continued from a checkpoint at this step (iteration)
  std::string resume_note;      // why a checkpoint found was not used (empty: none found, or used)
  long checkpoints = 0;         // checkpoints saved by this call
};

/// Time step of the run (see the header comment), without running it.
double motion_time_step(const Motion& motion, solver::Residual& residual, const solver::State& u,
                        const Eigen::Vector3d& cg_body, const RunSettings& settings, long* n_steps = nullptr);

/// Runs `motion` from state `u` (the steady state at motion.initial()) by settings.method,
/// advancing u in place (time-spectral: u is left at the first instance; rotating frame:
/// at the last attitude). Loads about ref.cg_body, which is also the centre of rotation.
/// Throws InputError when the method does not apply to the motion, StoppedError when
/// settings.stop_requested says so (after its checkpoint), and what the residual throws
/// (BadStateError) with the history written so far kept in "<forces_csv>.partial".
RunStats run_motion(const Motion& motion, solver::Residual& residual, solver::State& u,
                    const solver::LoadReference& ref, const RunSettings& settings,
                    const RunOutputs& outputs,
                    const std::function<void(const StepRecord&)>& on_step = {},
                    const std::function<void(const IterationRecord&)>& on_iteration = {});

/// Δt and number of steps of a dual-time run of `motion` (see RunSettings).
double dual_time_step(const Motion& motion, const RunSettings& settings, long* n_steps = nullptr);

/// The method's view of a motion: harmonic pitch (amplitude > 0), constant pitch rate or
/// constant roll rate (kinematics::PrescribedMotion::type).
MotionType motion_kind(const Motion& motion);

}  // namespace dynstab::motion
