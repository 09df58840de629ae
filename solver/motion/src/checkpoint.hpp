// Checkpoints of the motion runs, internal to dynstab::motion: restart after an
// interruption (RunOutputs::checkpoint). Time marching (explicit, dual time) below; the
// iterative runs (time spectral, rotating frame) at the end.
//
// A checkpoint holds the run's fingerprint (the caller's tag, the method, time scheme, Δt,
// planned steps, cell count), the step reached, the counters of RunStats, and the time
// levels of the state in the solver's cell order, bit for bit: the explicit run's Uⁿ, the
// dual-time run's Uⁿ and Uⁿ⁻¹ with the previous Δt. It is one file written atomically
// (temporary, then rename): text lines up to "data", then the doubles in native byte order.
// The history and the time series continue from their resumable partial files (Recorder).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/solver/run_loop.hpp"
#include "run_recorder.hpp"

namespace dynstab::motion::detail {

struct Checkpoint {
  long step = 0;                    // the state is that after this step
  double dt_previous = 0.0;         // dual time: Δt of the step that made Uⁿ (0: steady start)
  double wall_s = 0.0, step_s = 0.0, output_s = 0.0, max_courant = 0.0;
  long inner_iterations = 0, unconverged_steps = 0;
  std::vector<solver::State> levels;  // explicit: {Uⁿ}; dual time: {Uⁿ, Uⁿ⁻¹} (as loaded)
};

/// When to save and where; what a run starts from.
class Checkpointer {
 public:
  /// Enabled when outputs.checkpoint is set and settings.checkpoint_interval_s > 0.
  Checkpointer(const Motion& motion, const RunSettings& settings, const RunOutputs& outputs, double dt,
               long steps_planned, solver::index_t n_cells);

  bool enabled() const { return enabled_; }
  /// The checkpoint of this very run with `levels` time levels, if there is one; `note`
  /// says why a checkpoint file that exists is not used.
  std::optional<Checkpoint> load(std::size_t levels, std::string& note) const;
  /// Whether the interval has passed since the start or the last save.
  bool due() const;
  /// Saves c's counters with the time levels `levels` (not c.levels: no copy of the state;
  /// the caller has flushed the history first).
  void save(const Checkpoint& c, std::span<const solver::State* const> levels);
  /// Removes the file (the run completed), also one left by an earlier run.
  void remove() const;

 private:
  bool enabled_ = false;
  std::filesystem::path path_;
  std::string fingerprint_;
  solver::index_t n_cells_ = 0;
  const solver::Processes& processes_;
  double interval_s_ = 0.0;
  std::chrono::steady_clock::time_point last_;
};

/// The recorder of a time-marching run: continuing the partial outputs of `start` when
/// they reach its step (stats then take its counters and steps), or afresh (start reset,
/// stats.resume_note saying why).
std::unique_ptr<Recorder> start_recorder(const Motion& motion, solver::Residual& residual,
                                         const solver::LoadReference& ref, const RunOutputs& outputs,
                                         const RunSettings& settings, long last_step, RunStats& stats,
                                         const std::function<void(const StepRecord&)>& on_step,
                                         Checkpointer& checkpoints, std::optional<Checkpoint>& start);

/// After step stats.steps of a run ending at last_step: saves a checkpoint when one is due
/// (history flushed first; `levels` are Uⁿ and, dual time, Uⁿ⁻¹; dt_previous the Δt that
/// made Uⁿ) or when settings.stop_requested() says stop, and then throws StoppedError.
void checkpoint_or_stop(const Motion& motion, const RunSettings& settings, Checkpointer& checkpoints,
                        Recorder& recorder, RunStats& stats, long last_step, double wall_s, double dt_previous,
                        std::span<const solver::State* const> levels);

/// A time-marching method (explicit, dual time) as the run loop's stepper, with what the
/// outputs and a checkpoint need of its last step.
class MarchingStepper : public solver::Stepper {
 public:
  /// The loads the step computed (null: the recorder integrates them) and its inner iterations.
  virtual const solver::Loads* step_loads() const { return nullptr; }
  virtual int inner_iterations() const { return 0; }
  /// The time levels a checkpoint keeps (Uⁿ, and Uⁿ⁻¹ for BDF2) and the Δt that made Uⁿ.
  virtual std::vector<const solver::State*> levels() const = 0;
  virtual double dt_previous() const { return 0.0; }
  /// Uⁿ, the state after the last step.
  const solver::State& state() const { return *levels().front(); }
};

/// Makes the stepper of a time-marching run where it starts: from the checkpoint `start`
/// (its time levels moved into place), or, when there is none, from the steady state after
/// recording step 0. The stepper counts its steps and times in `stats`, the run's.
using MakeStepper = std::function<std::unique_ptr<MarchingStepper>(std::optional<Checkpoint>& start, Recorder& recorder,
                                                                   RunStats& stats)>;

/// A time-marching run of stats.steps_planned steps of stats.dt (at most settings.max_steps)
/// in the run loop: resumed from its checkpoint of `levels` time levels or started afresh,
/// after each step its history row and frame, then a checkpoint when due or the stop on
/// request (checkpoint_or_stop); the outputs committed at the end. t_start: when the run
/// began (its wall time, over every resume).
RunStats march(const Motion& motion, solver::Residual& residual, const solver::LoadReference& ref,
               const RunSettings& settings, const RunOutputs& outputs,
               const std::function<void(const StepRecord&)>& on_step, RunStats stats, std::size_t levels,
               std::chrono::steady_clock::time_point t_start, const MakeStepper& make_stepper);

/// A checkpoint of the iterative runs (time_spectral, rotating_frame): the solve's pseudo-
/// time progress and its states (the instances, or the rotating-frame state in body axes).
/// Their outputs are written once the solve ends, so there are no partial outputs to keep.
struct IterationCheckpoint {
  implicit::PseudoTimeProgress progress;
  double solve_s = 0.0;  // wall time of the iterations before the checkpoint
  std::vector<solver::State> levels;
};

/// When an iterative run saves and where; what it starts from. The file has its own magic
/// line and a fingerprint of the tag, method, instances, cell count and iteration settings.
class IterationCheckpointer {
 public:
  /// Enabled when outputs.checkpoint is set and settings.checkpoint_interval_s > 0.
  IterationCheckpointer(const Motion& motion, const RunSettings& settings, const RunOutputs& outputs,
                        solver::index_t n_cells);

  bool enabled() const { return enabled_; }
  /// The checkpoint of this very solve with `levels` states, if there is one; `note` says
  /// why a checkpoint file that exists is not used.
  std::optional<IterationCheckpoint> load(std::size_t levels, std::string& note) const;
  /// After an iteration the solve goes on from: saves the progress and `levels` when one is
  /// due or settings.stop_requested() says stop (stats.checkpoints counts them), and then
  /// throws StoppedError. solve_s: the iterations' wall time so far, over every resume.
  void after_iteration(const implicit::PseudoTimeProgress& progress, double solve_s,
                       std::span<const solver::State* const> levels, RunStats& stats);
  /// Removes the file (the solve completed), also one left by an earlier run.
  void remove() const;

 private:
  const Motion& motion_;
  const RunSettings& settings_;
  bool enabled_ = false;
  std::filesystem::path path_;
  std::string fingerprint_;
  solver::index_t n_cells_ = 0;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace dynstab::motion::detail
