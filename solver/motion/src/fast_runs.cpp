// The fast motion-run methods (dynstab/motion_run.hpp): dual time, time-spectral
// and rotating frame, each writing the same outputs as the explicit run.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "dynstab/errors.hpp"
#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/rotating_frame.hpp"
#include "dynstab/implicit/time_spectral.hpp"
#include "dynstab/kinematics.hpp"
#include "dynstab/motion_run.hpp"
#include "checkpoint.hpp"
#include "run_recorder.hpp"

namespace dynstab::motion {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double deg = std::numbers::pi / 180.0;

/// Loads at phase ωt from the instances' loads (every coefficient, total and per patch), by
/// the trigonometric interpolant of the instances (kinematics::trigonometric_interpolant).
solver::Loads interpolate_loads(const std::vector<solver::Loads>& instances, double phase) {
  solver::Loads out = instances.front();
  std::vector<double> c(instances.size());
  auto fill = [&](auto&& get) {
    for (std::size_t i = 0; i < instances.size(); ++i) c[i] = get(instances[i]);
    return kinematics::trigonometric_interpolant(c, phase);
  };
  for (std::size_t q = 0; q < 6; ++q) {
    out.total.coefficients[q] = fill([&](const solver::Loads& l) { return l.total.coefficients[q]; });
    for (std::size_t p = 0; p < out.patches.size(); ++p)
      out.patches[p].coefficients[q] = fill([&](const solver::Loads& l) { return l.patches[p].coefficients[q]; });
  }
  return out;
}

// The coefficients (CA, CY, CN, Cl, Cm, Cn) a run's derivatives are made of, which its loads
// criterion watches: CN and Cm for a harmonic pitch (Eq. 3.8), Cl for a roll (Eq. 3.17). The
// others are not used, and below Mach 1.2 CA and, at α = 0, the side loads keep moving by
// 1e-5 long after these have settled (docs/performance.md "Subsonic convergence").
constexpr std::array<bool, 6> pitch_loads{false, false, true, false, true, false};
constexpr std::array<bool, 6> roll_loads{false, false, false, true, false, false};

// A dual-time run's: CN and Cm of a pitch (harmonic, Eq. 3.8, or constant rate, Eq. 3.13),
// Cl of a roll (Eq. 3.17), all three when it pitches and rolls.
std::array<bool, 6> dual_time_loads(const Motion& m) {
  const MotionType kind = motion_kind(m);
  const bool pitches = kind == MotionType::harmonic_pitch || kind == MotionType::constant_pitch_rate;
  const bool rolls = kind == MotionType::constant_roll_rate || m.roll().rate != 0.0;
  std::array<bool, 6> watched{};
  for (std::size_t j = 0; j < 6; ++j) watched[j] = (pitches && pitch_loads[j]) || (rolls && roll_loads[j]);
  return watched;
}

implicit::SteadySettings iteration_settings(const RunSettings& s, const std::array<bool, 6>& watched) {
  implicit::SteadySettings it;
  it.pseudo.lusgs = s.lusgs;
  it.max_iterations = s.max_iterations;
  it.residual_drop = s.residual_drop;
  it.loads_tolerance = s.loads_tolerance;
  it.loads_window = 20;
  it.loads_watched = watched;
  it.pseudo.processes = s.processes;
  return it;
}

// The pseudo-time iterations' callback, the caller's in the run's terms.
std::function<void(const implicit::SteadyIteration&)> forward(const std::function<void(const IterationRecord&)>& cb,
                                                              const RunSettings& s) {
  if (!cb) return {};
  return [&cb, &s](const implicit::SteadyIteration& it) {
    cb({it.iteration, s.max_iterations, it.residual_drop, it.loads_change, it.coefficients, it.residual, it.cfl});
  };
}

/// One BDF2 dual-time step of the motion per step (its inner pseudo-time iterations on the
/// mesh placed at the new time).
class DualTimeStepper final : public detail::MarchingStepper {
 public:
  DualTimeStepper(const Motion& motion, solver::Residual& residual, const implicit::DualTimeSettings& settings,
                  solver::State& u, const solver::LoadReference& ref, double dt, RunStats& stats)
      : motion_(motion), residual_(residual), dual_(residual, ref, settings), u_(u), cg_(ref.cg_body), dt_(dt),
        stats_(stats), processes_(settings.pseudo.processes) {}
  implicit::DualTimeIntegrator& dual() { return dual_; }
  solver::StepRecord advance(long step) override {
    const auto t0 = Clock::now();
    const double t1 = static_cast<double>(step) * dt_;
    last_ = dual_.step(u_, static_cast<double>(step - 1) * dt_, dt_, rigid_frame(motion_.at(t1), cg_));
    stats_.max_courant = std::max(stats_.max_courant, processes_.max(dt_ / residual_.time_step(1.0)));
    stats_.step_s += seconds_since(t0);
    stats_.inner_iterations += last_.inner_iterations;
    if (!last_.converged) ++stats_.unconverged_steps;
    ++stats_.steps;
    return {};
  }
  const solver::Loads* step_loads() const override { return &last_.loads; }
  int inner_iterations() const override { return last_.inner_iterations; }
  std::vector<const solver::State*> levels() const override { return {&u_, &dual_.previous_level()}; }
  double dt_previous() const override { return dual_.previous_step(); }

 private:
  const Motion& motion_;
  solver::Residual& residual_;
  implicit::DualTimeIntegrator dual_;
  solver::State& u_;
  Eigen::Vector3d cg_;
  double dt_;
  RunStats& stats_;
  solver::Processes processes_;
  implicit::DualTimeStep last_;
};

}  // namespace

double dual_time_step(const Motion& m, const RunSettings& s, long* n_steps) {
  const MotionType kind = motion_kind(m);
  double period = 0.0, steps = 0.0;
  if (kind == MotionType::harmonic_pitch) {
    period = kinematics::period_of(m.pitch().omega);
    steps = s.steps_per_period;
  } else {
    const double rate = kind == MotionType::constant_pitch_rate ? m.pitch().rate : m.roll().rate;
    period = deg / std::abs(rate);  // the time to turn one degree
    steps = s.steps_per_degree;
  }
  if (!(steps > 0.0)) throw InputError("motion " + m.name() + ": dual-time steps per period or degree must be > 0");
  return implicit::physical_time_step(m.duration(), period, steps, n_steps);
}

namespace detail {

RunStats run_dual_time(const Motion& motion, solver::Residual& residual, solver::State& u,
                       const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                       const std::function<void(const StepRecord&)>& on_step) {
  const auto t_start = Clock::now();
  RunStats stats;
  stats.dt = dual_time_step(motion, s, &stats.steps_planned);
  implicit::DualTimeSettings ds;
  ds.max_inner = s.max_inner;
  ds.loads_watched = dual_time_loads(motion);
  ds.inner_rate_drop = s.inner_rate_drop;
  ds.pseudo.lusgs = s.lusgs;
  ds.pseudo.processes = s.processes;
  return march(motion, residual, ref, s, outputs, on_step, stats, 2, t_start,
               [&](std::optional<Checkpoint>& start, Recorder& recorder, RunStats& run) {
                 auto stepper = std::make_unique<DualTimeStepper>(motion, residual, ds, u, ref, run.dt, run);
                 if (start) {
                   stepper->dual().resume(start->levels[0], start->levels[1], start->dt_previous);
                   u = std::move(start->levels[0]);
                 } else {
                   stepper->dual().start_from_steady(u);  // the steady state fills both time levels: BDF2 from step one
                   recorder.record(0, 0.0, motion.at(0.0), u);
                 }
                 return stepper;
               });
}

RunStats run_time_spectral(const Motion& motion, solver::Residual& residual, solver::State& u,
                           const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                           const std::function<void(const StepRecord&)>& on_step,
                           const std::function<void(const IterationRecord&)>& on_iteration) {
  if (motion.roll().rate != 0.0)
    throw InputError("motion " + motion.name() + ": method \"time_spectral\" needs a periodic motion (roll_rate = 0)");
  const auto t_start = Clock::now();
  const double omega = std::abs(motion.pitch().omega);
  const double period = kinematics::period_of(omega);
  implicit::TimeSpectralSettings ts;
  ts.instances = s.instances;
  ts.iterations = iteration_settings(s, pitch_loads);
  RunStats stats;
  // A checkpoint of this very run holds the instances and the iterations' progress.
  IterationCheckpointer checkpoints(motion, s, outputs, residual.mesh().n_cells);
  std::optional<IterationCheckpoint> start = checkpoints.load(static_cast<std::size_t>(s.instances), stats.resume_note);
  std::vector<solver::State> instances;  // empty: each starts from u
  implicit::PseudoTimeResume resume;
  if (start) {
    instances = std::move(start->levels);
    resume.from = &start->progress;
    stats.resumed_from_step = start->progress.iteration;
  }
  const double solve_before = start ? start->solve_s : 0.0;  // of the runs before the checkpoint
  const auto t_solve = Clock::now();
  resume.after = [&](const implicit::PseudoTimeProgress& progress) {
    std::vector<const solver::State*> levels;
    for (const solver::State& v : instances) levels.push_back(&v);
    checkpoints.after_iteration(progress, solve_before + seconds_since(t_solve), levels, stats);
  };
  const implicit::FrameAtTime frame_at = [&](double t) { return rigid_frame(motion.at(t), ref.cg_body); };
  const implicit::TimeSpectralResult res = implicit::solve_time_spectral(
      residual, instances, u, period, frame_at, ref, ts, forward(on_iteration, s), resume);

  stats.steps = res.iterations;
  stats.converged = res.converged;
  stats.step_s = solve_before + res.wall_s;
  // The periodic solution over the motion's periods, 64 samples per period.
  constexpr int samples_per_period = 64;
  const long n_rows = std::max(1L, std::lround(motion.duration() / period * samples_per_period));
  stats.steps_planned = n_rows;
  stats.dt = period / samples_per_period;
  Recorder recorder(motion, residual, ref, outputs, s.frames, n_rows, n_rows, stats, on_step, s.processes);
  const auto t_out = Clock::now();
  std::vector<solver::Loads> loads;
  for (const auto& v : instances)
    loads.push_back(s.processes.whole_loads(residual.mesh(), v, residual.free_stream(), ref));
  for (long k = 0; k <= n_rows; ++k) {
    const double t = static_cast<double>(k) * stats.dt;
    recorder.row(k, t, motion.at(t), interpolate_loads(loads, omega * t));
  }
  // The instances: their own table and the solution frames.
  if (!outputs.forces_csv.empty() && s.processes.writes()) {
    HistoryWriter table(outputs.forces_csv.parent_path() / "instances.csv", s.processes.files_mesh(residual.mesh()));
    for (std::size_t n = 0; n < instances.size(); ++n) table.row(static_cast<long>(n), res.times[n], motion.at(res.times[n]), loads[n]);
    table.commit();
  }
  for (std::size_t n = 0; n < instances.size(); ++n)
    recorder.frame(static_cast<long>(n), res.times[n], motion.at(res.times[n]), instances[n]);
  recorder.commit();
  checkpoints.remove();
  stats.output_s = seconds_since(t_out);
  u = instances.front();
  stats.wall_s = solve_before + seconds_since(t_start);
  return stats;
}

RunStats run_rotating_frame(const Motion& motion, solver::Residual& residual, solver::State& u,
                            const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                            const std::function<void(const StepRecord&)>& on_step,
                            const std::function<void(const IterationRecord&)>& on_iteration) {
  const auto t_start = Clock::now();
  const Attitude a0 = motion.initial();
  RunStats stats;
  // A checkpoint of this very run holds the body-frame state and the iterations' progress.
  IterationCheckpointer checkpoints(motion, s, outputs, residual.mesh().n_cells);
  std::optional<IterationCheckpoint> start = checkpoints.load(1, stats.resume_note);
  // Body-axis momentum of the steady start; the solve is in the rolling body frame.
  solver::State u_body = start ? std::move(start->levels.front()) : implicit::rotate_momentum(u, a0.R.transpose());
  implicit::PseudoTimeResume resume;
  if (start) {
    resume.from = &start->progress;
    stats.resumed_from_step = start->progress.iteration;
  }
  const double solve_before = start ? start->solve_s : 0.0;  // of the runs before the checkpoint
  const auto t_solve = Clock::now();
  resume.after = [&](const implicit::PseudoTimeProgress& progress) {
    const solver::State* levels[] = {&u_body};
    checkpoints.after_iteration(progress, solve_before + seconds_since(t_solve), levels, stats);
  };
  const implicit::SteadyResult res = implicit::solve_rotating_frame(
      residual, u_body, a0.p_star, ref, iteration_settings(s, roll_loads), forward(on_iteration, s), resume);
  stats.steps = res.iterations;
  stats.converged = res.converged;
  stats.step_s = solve_before + res.wall_s;

  // Steady in the body frame: the same body-axis loads at every attitude, one row per degree.
  const double roll_deg = std::abs(motion.roll().rate) * motion.duration() / deg;
  const long n_rows = std::max(2L, static_cast<long>(std::ceil(roll_deg - 1e-9)));
  stats.steps_planned = n_rows;
  stats.dt = motion.duration() / static_cast<double>(n_rows);
  Recorder recorder(motion, residual, ref, outputs, s.frames, n_rows, n_rows, stats, on_step, s.processes);
  const auto t_out = Clock::now();
  for (long k = 0; k <= n_rows; ++k) {
    const double t = static_cast<double>(k) * stats.dt;
    recorder.row(k, t, motion.at(t), res.loads);
  }
  // One frame: every other attitude's would be this field turned with the mesh.
  recorder.frame(0, 0.0, a0, implicit::rotate_momentum(u_body, a0.R));
  recorder.commit();
  checkpoints.remove();
  stats.output_s = seconds_since(t_out);
  u = implicit::rotate_momentum(u_body, motion.at(motion.duration()).R);
  stats.wall_s = solve_before + seconds_since(t_start);
  return stats;
}

}  // namespace detail
}  // namespace dynstab::motion
