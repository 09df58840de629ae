// The steady (static-attitude) solve of the solver stage: from the free stream (or a saved
// solution) to a converged flow, its loads history and solution.cgns.
//
// Each step: residual (residual.hpp) → convergence check → Δt (local or global CFL) →
// time step (time_integrator.hpp) → loads (loads.hpp) into the history. Converged when the
// L2 norm of dρ/dt has fallen by `residual_drop` from its first value and no force or
// moment coefficient has moved by more than `load_tolerance` over the last `load_window`
// steps (a criterion set to 0 is off; the residual alone can fall while the base flow,
// which carries much of CA, still moves). Progress lines show both and an estimate of the time left. solution.cgns and
// forces.csv are written every `output_interval` steps and at the end; a bad state stops
// the run with the cell and the step, the last good state saved as solution.cgns.
// residuals.csv (residual_history.hpp) is written with forces.csv: each equation's residual
// relative to its first, the Courant number and the load change, one row per step.
// With a checkpoint tag the run saves steady_checkpoint.bin (state_file.hpp: the state, the
// step, the first residual, the update's own state such as its CFL ramp, and while the
// limiter is frozen the state it was frozen at) every checkpoint interval and on a stop
// request; a run with the same tag continues from it to the very states and loads of a run
// that never stopped (tested bit for bit), and removes it when it ends.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <string>

#include "dynstab/mesh.hpp"
#include "dynstab/residual_history.hpp"
#include "dynstab/solver/config.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/limiter_freeze.hpp"
#include "dynstab/solver/processes.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state_file.hpp"

namespace dynstab::solver {

inline constexpr const char* steady_checkpoint_file = "steady_checkpoint.bin";

/// An update of step 4 in place of the explicit time step (e.g. one implicit pseudo-time
/// iteration, dynstab/implicit/steady.hpp), with what a checkpoint needs of its own state.
struct SteadyUpdate {
  using Fields = std::vector<std::pair<std::string, std::string>>;
  /// Advances u given dudt = R(u) just evaluated on the mesh placed by `frame`, evaluating
  /// through `residual` (which it may freeze). Throws BadStateError like the explicit step.
  std::function<void(LimiterFreeze& residual, const RigidFrame& frame, State& u, const State& dudt)> advance;
  /// Its state as checkpoint fields (keys "update.…"), and back from a checkpoint's fields
  /// (throws InputError when one is missing). Empty: the update has no state of its own.
  std::function<Fields()> save;
  std::function<void(const StateFile& checkpoint)> restore;
  /// The Courant number of the next iteration (its CFL ramp), for the residual history.
  std::function<double()> cfl;
  explicit operator bool() const { return static_cast<bool>(advance); }
};

struct SteadyInputs {
  const mesh::UnstructuredMesh* mesh = nullptr;  // written into solution.cgns
  const FvMesh* fv = nullptr;                    // built from *mesh (split: this process's part)
  // A solve split over several processes (processes.hpp; its `whole` is the FvMesh of
  // *mesh, its gather and part_of set): every process calls solve_steady, the writer writes
  // the files, and every process reads the states it starts from. Empty: one process.
  Processes processes;
  FlowConfig flow;
  SolverConfig solver;
  Eigen::Vector3d cg_body = Eigen::Vector3d::Zero();  // moment reference, D
  double diameter_m = 1.0;                            // dimensional outputs only
  std::filesystem::path out_dir;                      // solution.cgns, forces.csv
  int threads = 0;                                    // used when solver.threads = 0
  SteadyUpdate update;      // set: replaces the explicit step (solver.steady_method = implicit)
  std::string update_name;  // its name in the progress lines
  // Asked after every step; true: save solution.cgns, forces.csv and (with a tag) the
  // checkpoint, and throw StoppedError (a signal). Empty: never.
  std::function<bool()> stop_requested;
  // Non-empty: checkpoints fingerprinted with it (the task's inputs hash), every
  // checkpoint_interval_s of wall time (0: only on a stop request) and on a stop request.
  std::string checkpoint_tag;
  double checkpoint_interval_s = 600.0;
};

struct SteadyReport {
  long steps = 0;                 // last step number (a restart continues the count)
  bool converged = false;
  std::string reason;             // "density residual fell by … and loads steady (…)", "max_steps"
  double residual_ratio = 1.0;    // last L2(dρ/dt) / first
  double load_change = 0.0;       // largest coefficient change over the last load_window steps
  Coefficients total{};           // CA, CY, CN, Cl, Cm, Cn at the end
  double wall_s = 0.0;
  double us_per_cell_step = 0.0;  // wall time per cell per time step
  long resumed_from_step = 0;     // > 0: continued from a checkpoint of that step
  std::string resume_note;        // why a checkpoint that exists was not used
};

/// The time-left estimate of the progress lines: a criterion's log10 value (the residual drop,
/// the loads' change) at the printed steps, with the wall time. The rate is the slower of the
/// last `keep` points' and the last `recent` points': a steady solve often falls fast and then
/// slowly (the frozen Newton iterations' tail), and an estimate from the long trend alone
/// says "done" there while tens of costly steps remain.
class ConvergenceTrend {
 public:
  explicit ConvergenceTrend(std::size_t keep = 10, std::size_t recent = 3);
  void add(long step, double log10_value, double elapsed_s);
  /// Steps until the value reaches log10_target: 0 when it is there, the largest long when
  /// it is not falling or fewer than 3 points are known.
  long steps_to(double log10_target) const;
  /// Wall seconds per step over the recent points (a Newton iteration costs tens of LU-SGS
  /// ones); 0 with fewer than 2 points.
  double seconds_per_step() const;

 private:
  struct Point {
    long step;
    double value, elapsed_s;
  };
  const Point& recent_first() const { return points_[points_.size() - std::min(recent_, points_.size())]; }
  std::size_t keep_, recent_;
  std::deque<Point> points_;
};

/// Runs the steady solve. Progress goes to `log` (nullptr: silent). Throws CheckError for a
/// bad state (after saving the last good one), StoppedError on a stop request (after saving
/// the state), IoError for output failures.
SteadyReport solve_steady(const SteadyInputs& in, std::FILE* log = stdout);

}  // namespace dynstab::solver
