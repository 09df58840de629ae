// What every motion run writes, whatever its method (internal to dynstab::motion):
// the load history (forces.csv, written as "<path>.partial" row by row and renamed at the
// end, so that a killed run never leaves a truncated history under the final name), the
// CGNS time series of solution frames, and the on_step callback.
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <vector>

#include "dynstab/load_history.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/solution_series.hpp"

namespace dynstab::motion::detail {

/// forces.csv rows: step, time, α, φ, p*, q*, r* and the coefficients (total, per patch).
class HistoryWriter {
 public:
  /// resume_step ≥ 0: continues "<path>.partial" of a run that stopped after its checkpoint
  /// at that step, keeping the rows up to it (IoError when it has no row of that step).
  HistoryWriter(std::filesystem::path path, const solver::FvMesh& mesh, long resume_step = -1);
  void row(long step, double t, const Attitude& a, const solver::Loads& loads);
  /// Everything written so far is in the file (before a checkpoint).
  void flush();
  void commit();

 private:
  std::filesystem::path path_, partial_;
  std::ofstream out_;
  io::LoadHistory pending_;  // the row being written, in the columns of the mesh's wall patches
  long rows_ = 0;
};

class Recorder {
 public:
  /// `last_step`: the step of the last row (its frame is always written); frames are
  /// written every steps_planned / frames steps. With `resumable` the partial outputs
  /// survive a stop for a resume; resume_step ≥ 0 continues them from the checkpoint at
  /// that step (IoError when they do not reach it).
  /// Split over processes (`processes`), the loads are summed over them, each frame's
  /// state gathered, and only the writer writes.
  Recorder(const Motion& motion, solver::Residual& residual, const solver::LoadReference& ref,
           const RunOutputs& outputs, int frames, long steps_planned, long last_step, RunStats& stats,
           const std::function<void(const StepRecord&)>& on_step, const solver::Processes& processes,
           bool resumable = false, long resume_step = -1);

  /// Row, frame when due and callback for state u (inertial momentum) at step k; the loads
  /// are integrated unless given.
  void record(long k, double t, const Attitude& a, const solver::State& u, const solver::Loads* loads = nullptr,
              int inner_iterations = 0);
  /// Whether step k gets a solution frame.
  bool frame_due(long k) const { return k % stride_ == 0 || k == last_step_; }
  /// A history row alone (a row of a periodic or rotating-frame solution).
  void row(long k, double t, const Attitude& a, const solver::Loads& loads);
  /// A solution frame alone.
  void frame(long k, double t, const Attitude& a, const solver::State& u);
  /// The history written so far is on disk (the frames are, after each one).
  void flush() { history_.flush(); }
  /// Renames forces.csv and the time series onto their names.
  void commit();

 private:
  const Motion& motion_;
  solver::Residual& residual_;
  solver::LoadReference ref_;
  RunOutputs outputs_;
  long stride_ = 1, last_step_ = 0;
  RunStats& stats_;
  const std::function<void(const StepRecord&)>& on_step_;
  void write_frame(long k, double t, const Attitude& a, const solver::State& u, const solver::FvMesh& mesh);

  const solver::Processes& processes_;
  HistoryWriter history_;
  std::unique_ptr<SolutionSeries> series_;
};

}  // namespace dynstab::motion::detail
