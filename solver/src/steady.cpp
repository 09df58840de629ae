// The steady solve (dynstab/solver/steady.hpp).
#include "dynstab/solver/steady.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>

#include "dynstab/solver/output.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::solver {

namespace {

using Clock = std::chrono::steady_clock;

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

constexpr const char* checkpoint_magic = "dynstab steady checkpoint 1";

}  // namespace

ConvergenceTrend::ConvergenceTrend(std::size_t keep, std::size_t recent)
    : keep_(std::max<std::size_t>(keep, 2)), recent_(std::clamp<std::size_t>(recent, 2, keep_)) {}

void ConvergenceTrend::add(long step, double log10_value, double elapsed_s) {
  points_.push_back({step, log10_value, elapsed_s});
  while (points_.size() > keep_) points_.pop_front();
}

long ConvergenceTrend::steps_to(double log10_target) const {
  if (points_.empty()) return std::numeric_limits<long>::max();
  const double now = points_.back().value;
  if (now <= log10_target) return 0;
  if (points_.size() < 3) return std::numeric_limits<long>::max();
  auto slope_from = [&](const Point& a) {
    const Point& b = points_.back();
    return (b.value - a.value) / double(b.step - a.step);
  };
  const double slope = std::max(slope_from(points_.front()), slope_from(recent_first()));
  return slope < 0.0 ? static_cast<long>(std::ceil((log10_target - now) / slope)) : std::numeric_limits<long>::max();
}

double ConvergenceTrend::seconds_per_step() const {
  if (points_.size() < 2) return 0.0;
  const Point& a = recent_first();
  const Point& b = points_.back();
  return b.step > a.step ? (b.elapsed_s - a.elapsed_s) / double(b.step - a.step) : 0.0;
}

SteadyReport solve_steady(const SteadyInputs& in, std::FILE* log) {
  if (!in.mesh || !in.fv) throw InputError("solve_steady: no mesh");
  const FvMesh& fv = *in.fv;
  const SolverConfig& cfg = in.solver;
  if (cfg.threads > 0) set_threads(cfg.threads);
  else if (in.threads > 0) set_threads(in.threads);
  const auto t_start = Clock::now();

  const FreeStream fs = in.flow.free_stream();
  const Dimensional dim = in.flow.dimensional(in.diameter_m);
  constexpr double deg = std::numbers::pi / 180.0;
  const RigidFrame frame = RigidFrame::attitude(in.flow.alpha_deg * deg, in.flow.phi_deg * deg, in.cg_body);
  LoadReference ref;
  ref.cg_body = in.cg_body;
  const std::filesystem::path sol_path = in.out_dir / solution_file;
  const std::filesystem::path csv_path = in.out_dir / loads::history_file;
  const std::filesystem::path checkpoint_path = in.out_dir / steady_checkpoint_file;
  const std::filesystem::path residuals_path = in.out_dir / io::residual_history_file;
  const bool checkpoints = !in.checkpoint_tag.empty();
  const bool use_update = cfg.steady_method == SteadyMethod::implicit;
  if (use_update && !in.update)
    throw InputError("solve_steady: steady_method = \"implicit\" needs the implicit update (SteadyInputs::update)");
  // Everything else that fixes the sequence of states is in the caller's tag.
  const std::string fingerprint = single_line(in.checkpoint_tag) + "|cells " + std::to_string(fv.n_cells) + "|" +
                                  (use_update ? "update " + single_line(in.update_name) : "explicit");
  Residual residual(fv, fs, cfg.scheme);
  SteadyReport rep;

  // 1. Initial state: the free stream, the saved solution (restart), or the checkpoint of
  //    this very run (resume).
  SolutionInfo info{0, 0.0, in.flow.mach, in.flow.alpha_deg, in.flow.phi_deg, in.flow.gamma};
  State u;
  State u_frozen;       // the state the limiter was frozen at (its ψ are recorded there)
  double r0 = 0.0;      // the density residual the drop is measured from
  io::ResidualHistory residuals;
  // A continued run keeps the rows before its first step (the step it continues from is
  // evaluated again, and recorded again, by the loop).
  auto read_residuals = [&]() {
    std::error_code ec;
    if (!std::filesystem::exists(residuals_path, ec)) return;
    residuals = io::read_residual_history(residuals_path);
    residuals.truncate_after(info.step - 1);
  };
  long first_step = 0;  // the step the run started from (the loads window counts from it)
  const std::vector<std::string> families = wall_families(fv);
  io::LoadHistory history = io::make_load_history(families, 0);
  auto ends_at = [&](long step) {
    return history.n_rows() > 0 && history.column("step").back() == static_cast<double>(step);
  };
  auto last_total = [&]() {
    Coefficients c{};
    for (std::size_t k = 0; k < c.size(); ++k) c[k] = history.column(loads::coefficient_names[k]).back();
    return c;
  };
  auto read_history = [&]() {
    std::error_code ec;
    if (!std::filesystem::exists(csv_path, ec)) return false;
    history = io::read_load_history(csv_path);
    if (history.families() != families) throw IoError(csv_path.string() + ": its wall patches are not the mesh's");
    history.keep_steps_through(info.step);
    return ends_at(info.step);
  };
  std::optional<StateFile> resume;
  std::string limiter;  // of the checkpoint: live, recording (ψ at the next evaluation), frozen
  if (checkpoints && !cfg.restart) {
    std::string why;
    resume = read_state_file(checkpoint_path, checkpoint_magic, fv.n_cells, why);
    const std::string* tag = resume ? resume->find("fingerprint") : nullptr;
    if (resume && (!tag || *tag != fingerprint)) {
      why = "it is of another run (" + (tag ? *tag : std::string("no fingerprint")) + ")";
      resume.reset();
    }
    if (resume) {
      try {
        info.step = std::stol(resume->at("step"));
        info.time = std::stod(resume->at("time"));
        r0 = std::stod(resume->at("first_residual"));
        first_step = std::stol(resume->at("first_step"));
        limiter = resume->at("limiter");
      } catch (const std::exception&) {
        why = "a counter is missing or unreadable";
        resume.reset();
      }
    }
    if (resume && resume->levels.size() != (limiter == "frozen" ? 2u : 1u)) {
      why = "its states do not match its limiter (" + limiter + ")";
      resume.reset();
    }
    if (resume && !read_history()) {
      why = csv_path.string() + " does not reach its step " + std::to_string(info.step);
      resume.reset();
    }
    if (!resume && std::filesystem::exists(checkpoint_path)) {
      rep.resume_note = checkpoint_path.string() + ": not resumed: " + why;
      if (log) std::fprintf(log, "solve: %s; starting afresh\n", rep.resume_note.c_str());
      info.step = 0, info.time = 0.0, r0 = 0.0, first_step = 0;
      history = io::make_load_history(families, 0);
    }
  }
  if (resume) {
    u = std::move(resume->levels[0]);
    if (limiter != "live") residual.freeze_limiter();
    if (limiter == "frozen") {  // ψ recorded again at the same state: the same values
      u_frozen = std::move(resume->levels[1]);
      State scratch(fv.n_cells);
      residual.evaluate(u_frozen, frame, scratch);
    }
    if (use_update && in.update.restore) in.update.restore(*resume);
    rep.resumed_from_step = info.step;
    read_residuals();
    if (log) std::fprintf(log, "solve: resumed from its checkpoint %s at step %ld\n", checkpoint_path.c_str(), info.step);
  } else if (cfg.restart) {
    SolutionInfo saved;
    u = read_solution(sol_path, fv, &saved);
    info.step = saved.step;
    info.time = saved.time;
    first_step = info.step;
    read_history();
    read_residuals();
    if (log) std::fprintf(log, "solve: restart from %s at step %ld\n", sol_path.c_str(), info.step);
  } else {
    u = uniform_state(fv.n_cells, fs.inertial(), fs.gas);
  }
  if (!ends_at(info.step))
    append_loads(history, info.step, info.time, in.flow.alpha_deg, in.flow.phi_deg, 0, 0, 0, integrate_loads(fv, u, fs, ref));

  TimeIntegrator integrator(cfg.time_integrator, fs.gas, fv.cell_from_mesh);
  State dudt(fv.n_cells);
  std::vector<double> dt_local;
  const RhsFunction rhs = [&](const State& s, double, State& d) { residual.evaluate(s, frame, d); };
  auto save = [&]() {
    write_solution(sol_path, *in.mesh, fv, u, fs, dim, frame, info, in.solver.field_precision, &residuals);
    io::write_load_history(csv_path, history);
    io::write_residual_history(residuals_path, residuals);
  };
  auto last_checkpoint = Clock::now();
  auto save_checkpoint = [&]() {  // the histories first: a checkpoint never outruns them
    io::write_load_history(csv_path, history);
    io::write_residual_history(residuals_path, residuals);
    const bool frozen = residual.limiter_frozen() && !residual.limiter_recording();
    SteadyUpdate::Fields fields{{"fingerprint", fingerprint},
                                {"step", std::to_string(info.step)},
                                {"time", exact_number(info.time)},
                                {"first_residual", exact_number(r0)},
                                {"first_step", std::to_string(first_step)},
                                {"limiter", frozen                          ? "frozen"
                                            : residual.limiter_recording() ? "recording"
                                                                           : "live"}};
    if (use_update && in.update.save)
      for (auto& f : in.update.save()) fields.push_back(std::move(f));
    if (frozen) write_state_file(checkpoint_path, checkpoint_magic, fields, {&u, &u_frozen});
    else write_state_file(checkpoint_path, checkpoint_magic, fields, {&u});
    last_checkpoint = Clock::now();
  };
  auto remove_checkpoint = [&]() {
    std::error_code ec;
    std::filesystem::remove(checkpoint_path, ec);
  };
  std::string stepping;
  if (use_update) {
    stepping = in.update_name.empty() ? "implicit" : in.update_name;
  } else {
    char b[96];
    std::snprintf(b, sizeof b, "%s, CFL %.3g%s", std::string(time_scheme_name(cfg.time_integrator)).c_str(), cfg.cfl,
                  cfg.local_time_stepping ? " (local time steps)" : "");
    stepping = b;
  }
  if (log)
    std::fprintf(log, "solve: %d cells, M %.4g, alpha %.4g deg, phi %.4g deg, %s + %s, %s, %d threads\n", fv.n_cells,
                 in.flow.mach, in.flow.alpha_deg, in.flow.phi_deg, std::string(flux_scheme_name(cfg.scheme.flux)).c_str(),
                 std::string(limiter_name(cfg.scheme.limiter)).c_str(), stepping.c_str(), max_threads());

  double t = info.time;
  ConvergenceTrend trend;       // log10 residual ratio at the print points
  ConvergenceTrend load_trend;  // log10 load change at the print points (full windows only)
  const auto loop_start = Clock::now();
  long steps_run = 0;
  rep.reason = "max_steps";
  while (true) {
    // 2. Residual at the current state, its norm, convergence.
    const bool recording = residual.limiter_recording();
    try {
      residual.evaluate(u, frame, dudt);
      if (recording) u_frozen = u;  // for a checkpoint: ψ are a function of this state
    } catch (const BadStateError& e) {
      remove_checkpoint();
      save();
      throw CheckError("solve: step " + std::to_string(info.step) + ": " + e.what() + "; the last good state (step " +
                       std::to_string(info.step) + ") is saved in " + sol_path.string() +
                       " (set [solver] restart = true to continue from it, e.g. with a smaller cfl)");
    }
    const std::array<double, 5> norms = residual_norms(dudt);
    const double rn = norms[0];
    if (r0 == 0.0) r0 = rn > 0.0 ? rn : 1.0;

    rep.residual_ratio = rn / r0;
    const std::size_t n_rows = history.n_rows();
    rep.load_change = 0.0;
    const long window = static_cast<long>(cfg.load_window);
    const bool full_window = static_cast<long>(n_rows) > window && info.step - first_step >= window;
    if (full_window) {
      for (auto name : loads::coefficient_names) {
        const std::vector<double>& total = history.column(name);
        double lo = 1e300, hi = -1e300;
        for (std::size_t i = n_rows - static_cast<std::size_t>(window) - 1; i < n_rows; ++i) {
          lo = std::min(lo, total[i]);
          hi = std::max(hi, total[i]);
        }
        rep.load_change = std::max(rep.load_change, hi - lo);
      }
    }
    io::ResidualRow row;
    row.iteration = info.step;
    for (std::size_t k = 0; k < norms.size(); ++k) row.residual[k] = norms[k];
    if (!use_update) row.cfl = cfg.cfl;
    else if (in.update.cfl) row.cfl = in.update.cfl();
    if (full_window) row.load_change = rep.load_change;
    residuals.append(row);

    // Converged when every criterion that is on holds: the residual has fallen enough and
    // the loads have stopped moving.
    const bool residual_ok = cfg.residual_drop <= 0.0 || rep.residual_ratio <= cfg.residual_drop;
    const bool loads_ok = cfg.load_tolerance <= 0.0 || (full_window && rep.load_change <= cfg.load_tolerance);
    if (residual_ok && loads_ok) {
      rep.converged = true;
      char b[160];
      if (cfg.residual_drop > 0.0 && cfg.load_tolerance > 0.0)
        std::snprintf(b, sizeof b, "density residual fell by %.2g and loads steady (max change %.2g over %ld steps)",
                      rep.residual_ratio, rep.load_change, window);
      else if (cfg.residual_drop > 0.0)
        std::snprintf(b, sizeof b, "density residual fell by %.2g", rep.residual_ratio);
      else
        std::snprintf(b, sizeof b, "loads steady (max change %.2g over %ld steps)", rep.load_change, window);
      rep.reason = b;
    }

    // 3. Progress.
    const double elapsed = std::chrono::duration<double>(Clock::now() - loop_start).count();
    const bool last = rep.converged || info.step - first_step >= cfg.max_steps;  // a resumed run counts from its start
    if (log && (steps_run % cfg.print_interval == 0 || last)) {
      const double lr = std::log10(std::max(rep.residual_ratio, 1e-300));
      trend.add(info.step, lr, elapsed);
      const double lc = std::log10(std::max(rep.load_change, 1e-300));
      if (full_window) load_trend.add(info.step, lc, elapsed);
      // Steps until every criterion that does not hold yet would hold at its recent rate, at
      // the recent cost per step.
      const double recent_per_step = trend.seconds_per_step();
      const double per_step = recent_per_step > 0.0 ? recent_per_step : steps_run > 0 ? elapsed / double(steps_run) : 0.0;
      long left = static_cast<long>(cfg.max_steps) - (info.step - first_step);
      long needed = 0;
      if (cfg.residual_drop > 0.0 && !residual_ok) needed = std::max(needed, trend.steps_to(std::log10(cfg.residual_drop)));
      if (cfg.load_tolerance > 0.0 && !loads_ok)
        needed = std::max(needed, full_window ? load_trend.steps_to(std::log10(cfg.load_tolerance))
                                              : static_cast<long>(cfg.load_window) - steps_run);
      left = std::min(left, needed);
      const Coefficients c = last_total();
      std::fprintf(log, "  step %7ld  res %.3e  CA %+.5f CN %+.5f Cm %+.5f  dC %.1e  %.3f s/step  left ~%s\n",
                   info.step, rep.residual_ratio, c[0], c[2], c[4], rep.load_change, per_step,
                   hms(double(std::max(left, 0L)) * per_step).c_str());
      std::fflush(log);
    }
    if (last) break;
    const bool freeze = cfg.freeze_limiter_drop > 0.0 && !residual.limiter_frozen() && rep.residual_ratio <= cfg.freeze_limiter_drop;

    // 4. Time step.
    StepSize dt;
    if (use_update) {
      // Pseudo-time iterations: no physical time passes.
    } else if (cfg.local_time_stepping) {
      residual.local_time_steps(cfg.cfl, dt_local);
      dt.local = dt_local;
    } else {
      dt.global = residual.time_step(cfg.cfl);
    }
    try {
      if (use_update)
        in.update.advance(residual, frame, u, dudt);
      else
        integrator.step(u, t, dt, dudt, rhs);
    } catch (const BadStateError& e) {
      remove_checkpoint();
      save();
      throw CheckError("solve: step " + std::to_string(info.step + 1) + ": " + e.what() + "; the last good state (step " +
                       std::to_string(info.step) + ") is saved in " + sol_path.string() +
                       " (set [solver] restart = true to continue from it, e.g. with a smaller cfl)");
    }
    if (freeze) {  // after the step: the next evaluation, at the new state, records ψ
      residual.freeze_limiter();  // (docs/performance.md, "Limiter freezing")
      if (log) std::fprintf(log, "  step %7ld  limiter frozen (density residual %.3e <= freeze_limiter_drop)\n", info.step, rep.residual_ratio);
    }
    ++steps_run;
    ++info.step;
    if (!use_update && !cfg.local_time_stepping) t += dt.global;
    info.time = t;
    append_loads(history, info.step, t, in.flow.alpha_deg, in.flow.phi_deg, 0, 0, 0, integrate_loads(fv, u, fs, ref));
    if (info.step % cfg.output_interval == 0) save();
    const bool stop = in.stop_requested && in.stop_requested();
    if (checkpoints && (stop || (in.checkpoint_interval_s > 0.0 &&
                                 std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                                     in.checkpoint_interval_s)))
      save_checkpoint();
    if (stop) {
      save();
      throw StoppedError("solve: stopped on request after step " + std::to_string(info.step) + "; the state is saved in " +
                         sol_path.string() +
                         (checkpoints ? " and its checkpoint in " + checkpoint_path.string() +
                                            ": the same command continues from it"
                                      : std::string(" (set [solver] restart = true to continue from it)")));
    }
  }
  remove_checkpoint();
  save();
  rep.steps = info.step;
  rep.total = last_total();
  rep.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  const double loop_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  rep.us_per_cell_step = steps_run > 0 ? 1e6 * loop_s / (double(steps_run) * fv.n_cells) : 0.0;
  if (log)
    std::fprintf(log, "solve: %s after step %ld (%s); CA %.5f CN %.5f Cm %.5f; %.2f us per cell and step\n",
                 rep.converged ? "converged" : "stopped", rep.steps, rep.reason.c_str(), rep.total[0], rep.total[2],
                 rep.total[4], rep.us_per_cell_step);
  return rep;
}

}  // namespace dynstab::solver
