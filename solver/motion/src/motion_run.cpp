// The prescribed-motion time loop (dynstab/motion_run.hpp; paper §2.4, Chapter 3).
#include "dynstab/motion_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/solution_series.hpp"
#include "checkpoint.hpp"
#include "run_recorder.hpp"

namespace dynstab::motion {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

solver::RigidFrame rigid_frame(const Attitude& a, const Eigen::Vector3d& cg_body) {
  solver::RigidFrame f;
  f.R = a.R;
  f.omega_body = a.omega_body;
  f.cg_velocity_inertial = Eigen::Vector3d::Zero();
  f.cg_body = cg_body;
  return f;
}

solver::RigidFrame static_frame(const Attitude& a, const Eigen::Vector3d& cg_body) {
  solver::RigidFrame f;
  f.R = a.R;
  f.cg_body = cg_body;
  return f;
}

double motion_time_step(const Motion& motion, solver::Residual& residual, const solver::State& u,
                        const Eigen::Vector3d& cg_body, const RunSettings& s, long* n_steps) {
  const double duration = motion.duration();
  double dt = s.time_step;
  long n = 0;
  if (dt > 0.0) {
    n = std::max(1L, std::lround(duration / dt));
  } else {
    if (!(s.cfl > 0.0)) throw InputError("motion " + motion.name() + ": CFL number must be > 0");
    solver::State dudt(u.size());
    double dt_min = std::numeric_limits<double>::infinity();
    const int samples = std::max(1, s.cfl_samples);
    for (int k = 0; k <= samples; ++k) {
      const double t = duration * k / samples;
      residual.evaluate(u, rigid_frame(motion.at(t), cg_body), dudt);  // u's halo is valid: only the wave speeds count
      dt_min = std::min(dt_min, residual.time_step(s.cfl));
    }
    if (s.processes) dt_min = s.processes.min(dt_min);  // one Δt for the whole mesh
    if (!(dt_min > 0.0) || !std::isfinite(dt_min))
      throw CheckError("motion " + motion.name() + ": no positive CFL time step");
    n = static_cast<long>(std::ceil(duration / dt_min * (1.0 - 1e-12)));
    n = std::max(1L, n);
  }
  if (n_steps) *n_steps = n;
  return duration / static_cast<double>(n);
}

namespace detail {
RunStats run_dual_time(const Motion&, solver::Residual&, solver::State&, const solver::LoadReference&,
                       const RunSettings&, const RunOutputs&, const std::function<void(const StepRecord&)>&);
RunStats run_time_spectral(const Motion&, solver::Residual&, solver::State&, const solver::LoadReference&,
                           const RunSettings&, const RunOutputs&, const std::function<void(const StepRecord&)>&,
                           const std::function<void(const IterationRecord&)>&);
RunStats run_rotating_frame(const Motion&, solver::Residual&, solver::State&, const solver::LoadReference&,
                            const RunSettings&, const RunOutputs&, const std::function<void(const StepRecord&)>&,
                            const std::function<void(const IterationRecord&)>&);

namespace {

/// One explicit Runge–Kutta step of the motion per step, the mesh placed by the motion at
/// each stage's time.
class ExplicitMotionStepper final : public MarchingStepper {
 public:
  ExplicitMotionStepper(const Motion& motion, solver::Residual& residual, solver::State& u, const Eigen::Vector3d& cg,
                        double dt, solver::TimeScheme scheme, const solver::Processes& processes, RunStats& stats)
      : residual_(residual), u_(u), dt_(dt), integrator_(scheme), dudt_(residual.mesh().n_cells), stats_(stats),
        processes_(processes),
        rhs_([this, &motion, cg](const solver::State& v, double tau, solver::State& dvdt) {
          const solver::RigidFrame frame = rigid_frame(motion.at(tau), cg);
          if (!processes_) return residual_.evaluate(v, frame, dvdt);
          scratch_ = v;  // a stage: its halo from the owners
          processes_.exchange(scratch_);
          solver::evaluate_agreed(residual_, processes_, scratch_, frame, dvdt);
        }) {}
  solver::StepRecord advance(long step) override {
    const auto t0 = Clock::now();
    const double t = static_cast<double>(step - 1) * dt_;
    rhs_(u_, t, dudt_);  // first stage, also the wave speeds of the Courant number
    stats_.max_courant = std::max(stats_.max_courant, processes_.max(dt_ / residual_.time_step(1.0)));
    integrator_.step(u_, t, solver::StepSize{dt_, {}}, dudt_, rhs_);
    stats_.step_s += seconds_since(t0);
    ++stats_.steps;
    return {};
  }
  std::vector<const solver::State*> levels() const override { return {&u_}; }

 private:
  solver::Residual& residual_;
  solver::State& u_;
  double dt_;
  solver::TimeIntegrator integrator_;
  solver::State dudt_;
  RunStats& stats_;
  const solver::Processes& processes_;
  solver::State scratch_;
  solver::RhsFunction rhs_;
};

RunStats run_explicit(const Motion& motion, solver::Residual& residual, solver::State& u,
                      const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                      const std::function<void(const StepRecord&)>& on_step) {
  const auto t_start = Clock::now();
  RunStats stats;
  stats.dt = motion_time_step(motion, residual, u, ref.cg_body, s, &stats.steps_planned);
  return march(motion, residual, ref, s, outputs, on_step, stats, 1, t_start,
               [&](std::optional<Checkpoint>& start, Recorder& recorder, RunStats& run) {
                 if (start) u = std::move(start->levels[0]);
                 else recorder.record(0, 0.0, motion.at(0.0), u);
                 return std::make_unique<ExplicitMotionStepper>(motion, residual, u, ref.cg_body, run.dt, s.time_scheme,
                                                                s.processes, run);
               });
}

}  // namespace
}  // namespace detail

MotionType motion_kind(const Motion& m) { return m.prescribed().type(); }

RunStats run_motion(const Motion& motion, solver::Residual& residual, solver::State& u,
                    const solver::LoadReference& ref, const RunSettings& s, const RunOutputs& outputs,
                    const std::function<void(const StepRecord&)>& on_step,
                    const std::function<void(const IterationRecord&)>& on_iteration) {
  const solver::FvMesh& mesh = residual.mesh();
  if (u.size() != mesh.n_cells)
    throw InputError("motion " + motion.name() + ": state has " + std::to_string(u.size()) +
                     " cells, the mesh " + std::to_string(mesh.n_cells));
  implicit::check_method(s.method, motion_kind(motion), motion.initial().alpha, "motion " + motion.name());
  if (s.processes && !(s.processes.whole && s.processes.gather && s.processes.part_of))
    throw InputError("motion " + motion.name() + ": a split run needs the whole mesh, gather and part_of (Processes)");
  RunStats stats;
  switch (s.method) {
    case implicit::Method::explicit_time: stats = detail::run_explicit(motion, residual, u, ref, s, outputs, on_step); break;
    case implicit::Method::dual_time: stats = detail::run_dual_time(motion, residual, u, ref, s, outputs, on_step); break;
    case implicit::Method::time_spectral:
      stats = detail::run_time_spectral(motion, residual, u, ref, s, outputs, on_step, on_iteration);
      break;
    case implicit::Method::rotating_frame:
      stats = detail::run_rotating_frame(motion, residual, u, ref, s, outputs, on_step, on_iteration);
      break;
  }
  stats.method = s.method;
  return stats;
}

}  // namespace dynstab::motion
