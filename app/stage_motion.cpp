// Motion stage tasks (see stage_motion.hpp; paper §2.4, Chapter 3).
#include "stage_motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dynstab/kinematics.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/mesh_cgns.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/residual_history.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/parallel.hpp"
#include "dynstab/solution_series.hpp"

namespace dynstab::app {

namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

/// Initial attitude (degrees) of run `run`: the steady solution it starts from.
std::pair<double, double> initial_attitude_deg(const Case& c, const motion::MotionConfig& m, std::size_t run) {
  if (!c.flow)
    throw InputError(c.file.file() + ": the motion runs need a [flow] table with at least mach = <M>");
  const motion::Attitude a = m.motion(c.flow->mach, run).initial();
  return {a.alpha * rad_to_deg, a.phi * rad_to_deg};
}

bool same_angle(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a)); }

std::string angle_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s = buf;
  for (char& ch : s)
    if (ch == '-') ch = 'm';
  return s;
}

/// What run `run` writes, from what is known before it runs: its series (the mesh, then
/// per frame 7 cell fields and the moved nodes, but for a frame at the reference placement)
/// and its histories. An explicit run's step count comes from the CFL condition on the
/// running solution, so unless time_step is given its frames are taken at the start and
/// the end and its rows (about 1 kB per step) are not counted. Frame times and row counts
/// as the runs have them (motion_run.hpp, run_recorder.hpp): step 0, every steps/frames
/// steps and the last; the instances at nT/N; 64 rows per period of a time-spectral run,
/// one per degree of a rotating frame.
std::uint64_t motion_output_bytes(const Case& c, const motion::MotionConfig& m, std::size_t run) {
  const motion::Motion motion = m.motion(c.flow->mach, run);
  std::vector<double> frame_times;
  long rows = 0, instance_rows = 0;
  if (m.method == implicit::Method::explicit_time || m.method == implicit::Method::dual_time) {
    long steps = 0;
    double dt = 0.0;
    if (m.method == implicit::Method::dual_time) {
      motion::RunSettings s;
      s.steps_per_period = m.steps_per_period;
      s.steps_per_degree = m.steps_per_degree;
      dt = motion::dual_time_step(motion, s, &steps);
    } else if (m.time_step > 0.0) {
      steps = std::max(1L, std::lround(motion.duration() / m.time_step));
      dt = motion.duration() / static_cast<double>(steps);
    }
    if (steps > 0) {
      const long stride = std::max(1L, steps / m.frames);
      for (long k = 0; k < steps; k += stride) frame_times.push_back(static_cast<double>(k) * dt);
      frame_times.push_back(static_cast<double>(steps) * dt);
      rows = steps + 1;
    } else {  // frames at the start, the end and, moved, in between
      frame_times.assign(static_cast<std::size_t>(m.frames) + 1, motion.duration() / 2);
      frame_times.front() = 0.0;
      frame_times.back() = motion.duration();
    }
  } else if (m.method == implicit::Method::time_spectral) {
    const double period = kinematics::period_of(motion.pitch().omega);
    for (int n = 0; n < m.instances; ++n) frame_times.push_back(period * n / m.instances);
    rows = std::max(1L, std::lround(motion.duration() / period * 64)) + 1;
    instance_rows = m.instances;
  } else {  // rotating frame: one frame, at the start
    const double roll_deg = std::abs(motion.roll().rate) * motion.duration() * rad_to_deg;
    frame_times = {0.0};
    rows = std::max(2L, static_cast<long>(std::ceil(roll_deg - 1e-9))) + 1;
  }
  // The series: the mesh, the reference state, the wall base (as many nodes as faces, near
  // enough: a closed surface of quadrilaterals has two more) and per frame 7 fields and Cp.
  const MeshSizeEstimate mesh = estimate_mesh_size(c);
  std::uint64_t bytes = mesh.cgns_bytes + solution_metadata_bytes +
                        motion::SolutionSeries::wall_base_bytes(mesh.wall_faces, mesh.wall_faces) +
                        history_bytes(c, rows) + (instance_rows > 0 ? history_bytes(c, instance_rows) : 0);
  for (double t : frame_times) {
    motion::Placement at;
    at.R = motion.at(t).R;
    bytes += motion::SolutionSeries::frame_bytes(mesh.nodes, mesh.cells, 7, m.field_precision, at.is_reference(),
                                                 mesh.wall_faces, mesh.wall_faces, 1);
  }
  return bytes;
}

/// The most work run `run` does: its pseudo-time iteration limit (time-spectral: each of its
/// instances; rotating frame), or its steps times the inner limit (dual time). An explicit
/// run's step comes from the Courant condition on the running solution: known only once it
/// starts, unless time_step is given.
void set_motion_work(Task& t, const Case& c, const motion::MotionConfig& m, std::size_t run) {
  const std::int64_t cells = estimate_mesh_size(c).cells;
  const motion::Motion motion = m.motion(c.flow->mach, run);
  if (m.method == implicit::Method::time_spectral) {
    set_work_bound(t, static_cast<double>(m.max_iterations) * m.instances, "instance iterations", cells,
                   cost_per_cell_us::time_spectral);
  } else if (m.method == implicit::Method::rotating_frame) {
    set_work_bound(t, m.max_iterations, "pseudo-time iterations", cells, cost_per_cell_us::rotating_frame);
  } else if (m.method == implicit::Method::dual_time) {
    motion::RunSettings s;
    s.steps_per_period = m.steps_per_period;
    s.steps_per_degree = m.steps_per_degree;
    long steps = 0;
    motion::dual_time_step(motion, s, &steps);
    set_work_bound(t, static_cast<double>(steps) * s.max_inner, "inner iterations", cells,
                   cost_per_cell_us::lusgs_iteration);
  } else if (m.time_step > 0.0) {
    const double steps = std::ceil(motion.duration() / m.time_step);
    const auto scheme = m.time_integrator.value_or(c.solver.time_integrator);
    set_work_bound(t, steps, "explicit steps", cells,
                   cost_per_cell_us::residual * (scheme == solver::TimeScheme::euler     ? 1
                                                 : scheme == solver::TimeScheme::ssp_rk2 ? 2
                                                                                         : 3));
  } else {
    t.work = "explicit steps set by the Courant number when it starts";
  }
}

}  // namespace

std::filesystem::path motion_folder(const std::filesystem::path& root, const std::string& run_name) {
  return root / ("motion_" + run_name);
}

Case steady_case_for(const Case& c, const motion::MotionConfig& m, std::size_t run) {
  const auto [alpha, phi] = initial_attitude_deg(c, m, run);
  // The case's own attitude (to round-off): the very same steady task, shared by the plan.
  if (same_angle(alpha, c.flow->alpha_deg) && same_angle(phi, c.flow->phi_deg)) return c;
  Case s = c;
  s.flow->alpha_deg = alpha;
  s.flow->phi_deg = phi;
  return s;
}

std::filesystem::path steady_folder_for(const Case& c, const StageFolders& folders,
                                        const motion::MotionConfig& m, std::size_t run) {
  const auto [alpha, phi] = initial_attitude_deg(c, m, run);
  if (same_angle(alpha, c.flow->alpha_deg) && same_angle(phi, c.flow->phi_deg)) return folders.steady;
  return folders.steady.parent_path() /
         (folders.steady.filename().string() + "_alpha" + angle_text(alpha) + "_phi" + angle_text(phi));
}

Task motion_task(const Case& c, const StageFolders& folders, const motion::MotionConfig& m, std::size_t run,
                 const std::filesystem::path& steady_dir) {
  const auto [alpha0, phi0] = initial_attitude_deg(c, m, run);
  const std::string name = m.run_name(run);
  Task t;
  t.label = "motion " + name;
  t.stage = "motion";
  t.dir = motion_folder(c.out_dir, name);
  // The CG is the pivot and the moment reference; D, p and T stay out (dimensional outputs
  // only); the steady start comes through the upstream task's hash.
  t.parameters = m.canonical() + "\nrun=" + std::to_string(run) + "\n" + c.flow->nondimensional_canonical() + "\n" +
                 c.solver.canonical() + "\n" + cg_parameter(c);
  t.outputs = {loads::history_file, solver::solution_file, convergence_file};
  t.output_bytes_estimate = motion_output_bytes(c, m, run);
  set_motion_work(t, c, m, run);
  const solver::FlowConfig flow = *c.flow;
  const solver::SolverConfig solver_config = c.solver;
  const motion::MotionConfig config = m;
  const double cg_x = c.geometry.cg_x, diameter_m = c.geometry.diameter_m;
  const std::filesystem::path mesh_path = folders.mesh / mesh::mesh_file;
  const std::filesystem::path steady_path = steady_dir / solver::solution_file;
  t.split = true;
  t.action = [=](const TaskContext& ctx) {
    solver::set_threads(solver_config.threads > 0 ? solver_config.threads : ctx.threads);
    const SolveMesh sm(mesh_path, ctx);
    const mesh::UnstructuredMesh& um = sm.whole();
    const solver::FvMesh& fv = sm.fv();
    solver::SolutionInfo info;
    solver::State u = solver::read_solution(steady_path, sm.whole_fv(), &info);  // the whole mesh's: see below
    if (!same_angle(info.alpha_deg, alpha0) || !same_angle(info.phi_deg, phi0) || !same_angle(info.mach, flow.mach))
      throw CheckError(steady_path.string() + ": steady solution at M " + std::to_string(info.mach) + ", alpha " +
                       std::to_string(info.alpha_deg) + ", phi " + std::to_string(info.phi_deg) + "; motion " +
                       name + " starts at M " + std::to_string(flow.mach) + ", alpha " + std::to_string(alpha0) +
                       ", phi " + std::to_string(phi0));
    const solver::FreeStream fs = flow.free_stream();
    solver::Residual residual(fv, fs, solver_config.scheme);
    const motion::Motion motion = config.motion(flow.mach, run);

    motion::RunSettings s;
    s.method = config.method;
    s.time_scheme = config.time_integrator.value_or(solver_config.time_integrator);
    s.cfl = config.cfl > 0.0 ? config.cfl : solver_config.cfl;
    s.time_step = config.time_step;
    s.frames = config.frames;
    s.steps_per_period = config.steps_per_period;
    s.steps_per_degree = config.steps_per_degree;
    s.inner_rate_drop = config.inner_rate_drop;
    s.instances = config.instances;
    s.max_iterations = config.max_iterations;
    s.residual_drop = config.residual_drop;
    s.loads_tolerance = config.loads_tolerance;
    s.lusgs = implicit::lusgs_settings(solver_config, fv.n_cells);
    solver::LoadReference ref;
    ref.cg_body = Eigen::Vector3d(cg_x, 0.0, 0.0);
    s.processes = sm.processes(fs, ref);
    u = s.processes.own_part(std::move(u));  // this process's part (one process: all of it)
    const bool writes = sm.writes();
    motion::RunOutputs out;
    out.forces_csv = ctx.task.dir / loads::history_file;
    out.solution_cgns = ctx.task.dir / solver::solution_file;
    out.mesh = &um;
    out.dimensional = flow.dimensional(diameter_m);
    out.field_precision = config.field_precision;
    // Restart after an interruption: a rerun of this very task (same inputs hash) continues.
    out.checkpoint = ctx.task.dir / motion_checkpoint_file;
    out.checkpoint_tag = ctx.inputs_hash;
    s.checkpoint_interval_s = 60.0 * config.checkpoint_minutes;
    s.stop_requested = ctx.stop_requested;

    const std::string method = std::string(implicit::method_name(config.method));
    const std::string type = std::string(motion::motion_type_name(config.type()));
    long n_steps = 0;
    std::string stepping;
    if (config.method == implicit::Method::explicit_time) {
      const double dt = motion::motion_time_step(motion, residual, u, ref.cg_body, s, &n_steps);
      s.time_step = dt;  // sampled once
      stepping = std::to_string(n_steps) + " explicit steps of " + format_number(dt) + " D/c (" +
                 std::string(solver::time_scheme_name(s.time_scheme)) + ")";
    } else if (config.method == implicit::Method::dual_time) {
      const double dt = motion::dual_time_step(motion, s, &n_steps);
      stepping = std::to_string(n_steps) + " dual-time (BDF2) steps of " + format_number(dt) + " D/c";
    } else if (config.method == implicit::Method::time_spectral) {
      stepping = "time-spectral, " + std::to_string(s.instances) + " instances";
    } else {
      stepping = "steady rotating frame";
    }
    std::fprintf(ctx.out, "motion %s: %s, %s (%d cells%s, %d threads)\n", name.c_str(), type.c_str(), stepping.c_str(),
                 sm.whole_fv().n_cells, sm.describe().c_str(), solver::max_threads());
    std::fflush(ctx.out);
    const long every = std::max(1L, n_steps / 20);
    const auto t0 = std::chrono::steady_clock::now();
    auto left = [&](double done, double total) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return done > 0.0 ? wall / done * (total - done) : 0.0;
    };
    long first_step = 0;  // > 0 after a resume: the rate counts this process's steps
    const auto on_step = [&](const motion::StepRecord& r) {
      if (n_steps == 0 || r.step % every != 0 || r.step == 0) return;
      const auto& k = r.loads->total.coefficients;
      std::fprintf(ctx.out, "  step %7ld  t %9.4f  alpha %7.3f  phi %8.3f  CN %9.5f  Cm %9.5f  Cl %10.6f", r.step, r.time,
                  r.attitude->alpha * rad_to_deg, r.attitude->phi * rad_to_deg, k[2], k[4], k[3]);
      if (r.inner_iterations > 0) std::fprintf(ctx.out, "  inner %2d", r.inner_iterations);
      std::fprintf(ctx.out, "  (%.0f s left)\n", left(double(r.step - first_step), double(n_steps - first_step)));
      std::fflush(ctx.out);
    };
    int first_iteration = -1;  // > 0 after a resume: the rate counts this process's iterations
    // The pseudo-time iterations of the time-spectral and rotating-frame solves: the density
    // residual and the load change (residual_history.hpp).
    io::ResidualHistory residuals;
    const std::filesystem::path residuals_path = ctx.task.dir / io::residual_history_file;
    const auto on_iteration = [&](const motion::IterationRecord& r) {
      if (first_iteration < 0) {
        first_iteration = r.iteration - 1;
        if (first_iteration > 0)
          std::fprintf(ctx.out, "motion %s: resumed from its checkpoint at iteration %d\n", name.c_str(), first_iteration);
        if (first_iteration > 0 && writes && std::filesystem::exists(residuals_path)) {
          residuals = io::read_residual_history(residuals_path);
          residuals.truncate_after(first_iteration);
        }
      }
      io::ResidualRow row;
      row.iteration = r.iteration;
      for (std::size_t q = 0; q < r.residual.size(); ++q) row.residual[q] = r.residual[q];
      row.cfl = r.cfl;
      if (std::isfinite(r.loads_change)) row.load_change = r.loads_change;
      residuals.append(row);
      if (writes) io::write_residual_history(residuals_path, residuals);  // every iteration: a kill loses none before its checkpoint
      if (r.iteration % 10 != 0) return;
      const auto& k = r.coefficients;
      // An upper bound on the time left: the iterations up to max_iterations at the mean
      // rate so far (the solve usually stops earlier, on its criteria).
      std::fprintf(ctx.out, "  iteration %4d  res %.2e  dC %.1e  CN %9.5f  Cm %9.5f  Cl %10.6f  (at most %.0f s left)\n",
                  r.iteration, r.residual_drop, r.loads_change, k[2], k[4], k[3],
                  left(double(r.iteration - first_iteration), double(r.max_iterations - first_iteration)));
      std::fflush(ctx.out);
    };
    bool first_record = true;
    long last_step = 0;
    double last_time = 0.0;
    motion::Attitude last_attitude{};
    const auto on_step_told = [&](const motion::StepRecord& r) {
      last_step = r.step;
      last_time = r.time;
      if (r.attitude) last_attitude = *r.attitude;
      if (first_record && r.step > 0) {  // a fresh run records step 0 first, a resumed one the step after its checkpoint
        first_step = r.step - 1;
        std::fprintf(ctx.out, "motion %s: resumed from its checkpoint at step %ld\n", name.c_str(), first_step);
      }
      first_record = false;
      on_step(r);
    };
    // A failed explicit or dual-time step leaves u at the last good state (both restore it):
    // saved in its own file for inspection, never over the checkpoint or a finished result.
    // Time-spectral and rotating-frame iterates have no such state; their checkpoint stays.
    const auto keep_last_finite_state = [&](const std::filesystem::path& dir, long step, double time,
                                            const motion::Attitude& attitude) -> std::string {
      const bool stepped = config.method == implicit::Method::explicit_time ||
                           config.method == implicit::Method::dual_time;
      const std::string checkpoint_note =
          std::filesystem::exists(dir / motion_checkpoint_file)
              ? "; its checkpoint " + (dir / motion_checkpoint_file).string() + " is kept as it was"
              : "";
      if (!stepped) return checkpoint_note;
      // Split over processes: the whole mesh's state, on the writer (every process gathers).
      const solver::StatesToWrite state(s.processes, u);
      if (!state.writes()) return checkpoint_note;
      const solver::State& last = state[0];
      for (const auto* v : last.vars())
        for (const double x : *v)
          if (!std::isfinite(x)) return checkpoint_note;
      solver::SolutionInfo at;
      at.step = step;
      at.time = time;
      at.mach = flow.mach;
      at.alpha_deg = attitude.alpha * rad_to_deg;
      at.phi_deg = attitude.phi * rad_to_deg;
      at.gamma = fs.gas.gamma;
      const std::filesystem::path path = dir / last_finite_state_file;
      try {
        solver::write_solution(path, um, sm.whole_fv(), last, fs, *out.dimensional,
                               motion::rigid_frame(attitude, ref.cg_body), at, solver::FieldPrecision::real_double);
      } catch (const std::exception& write_error) {
        return checkpoint_note + "; the last finite state could not be saved: " + write_error.what();
      }
      return "; the last finite state (step " + std::to_string(step) + ") is saved in " + path.string() +
             " for inspection" + checkpoint_note;
    };
    motion::RunStats stats;
    try {
      stats = motion::run_motion(motion, residual, u, ref, s, out, on_step_told, on_iteration);
    } catch (const solver::BadStateError& e) {
      // Where and what to change: the paper's forward Euler at Courant 0.5 diverges on the
      // level-2 mesh after ~850 steps (docs/performance.md, "explicit-level2").
      std::string hint;
      if (config.method == implicit::Method::explicit_time)
        hint = s.time_scheme == solver::TimeScheme::euler
                   ? "; forward Euler with the second-order scheme has no stability margin (at Courant 0.5 it "
                     "diverges on level 2): try time_integrator = \"ssp_rk2\" (stable at Courant 0.8 on level 2) "
                     "or a smaller cfl in [motion." + config.name + ".explicit]"
                   : "; try a smaller cfl in [motion." + config.name + ".explicit]";
      throw solver::BadStateError(std::string(e.what()) + " (motion " + name + ", after step " +
                                      std::to_string(last_step) + " of " + std::to_string(n_steps) + hint + ")" +
                                      keep_last_finite_state(ctx.task.dir, last_step, last_time, last_attitude),
                                  e.cell, e.density, e.pressure);
    }
    if (!stats.resume_note.empty()) std::fprintf(ctx.out, "motion %s: %s\n", name.c_str(), stats.resume_note.c_str());
    if (config.method == implicit::Method::explicit_time || config.method == implicit::Method::dual_time) {
      std::fprintf(ctx.out, "motion %s: %s (%s, %ld steps, %.1f s, %.3f us per cell and step, largest Courant number %.3f",
                  name.c_str(), out.forces_csv.c_str(), method.c_str(), stats.steps, stats.wall_s,
                  1e6 * stats.step_s / (static_cast<double>(std::max(1L, stats.steps)) * fv.n_cells), stats.max_courant);
      if (config.method == implicit::Method::dual_time)
        std::fprintf(ctx.out, ", %.1f inner iterations per step, %ld steps at the inner limit",
                    double(stats.inner_iterations) / double(std::max(1L, stats.steps)), stats.unconverged_steps);
      std::fprintf(ctx.out, ")\n");
    } else {
      std::fprintf(ctx.out, "motion %s: %s (%s, %s after %ld iterations, %.1f s)\n", name.c_str(), out.forces_csv.c_str(),
                  method.c_str(), stats.converged ? "converged" : "NOT converged (max iterations)", stats.steps,
                  stats.wall_s);
    }
    // Explicit and dual-time runs are time-accurate to their step (a dual-time step at its
    // inner limit is counted, not failed); the pseudo-time solves must meet their criteria.
    // A start that did not converge makes the run's result not converged either.
    std::string start_reason;
    const bool start_converged = read_convergence(steady_dir, &start_reason);
    const bool pseudo_time = config.method == implicit::Method::time_spectral ||
                             config.method == implicit::Method::rotating_frame;
    const bool converged = start_converged && (!pseudo_time || stats.converged);
    if (!writes) return;
    std::string reason = !start_converged ? "steady start not converged: " + start_reason
                         : pseudo_time    ? (stats.converged ? "converged" : "max_iterations") +
                                             std::string(" after ") + std::to_string(stats.steps) + " iterations"
                                          : std::to_string(stats.steps) + " time steps";
    if (config.method == implicit::Method::dual_time)
      reason += ", " + std::to_string(stats.unconverged_steps) + " at the inner iteration limit";
    write_convergence(ctx.task.dir, converged, reason);
    if (!residuals.rows.empty()) {
      io::write_residual_history(residuals_path, residuals);
      record_residual_history(ctx, ctx.task.label);
    }
    std::fflush(ctx.out);
  };
  return t;
}

}  // namespace dynstab::app
