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
#include "dynstab/solver/run_loop.hpp"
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

/// CA … Cn of one row of a loads history.
Coefficients coefficients_at(const io::LoadHistory& history, std::size_t row) {
  Coefficients c{};
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = history.column(loads::coefficient_names[k])[row];
  return c;
}

/// What the steady stepper works on: the solve's state and its histories.
struct SteadyContext {
  LimiterFreeze& residual;
  const RigidFrame& frame;
  const SolverConfig& cfg;
  const SteadyUpdate& update;
  bool use_update;
  State& u;
  State& u_frozen;  // the state the limiter was frozen at (its ψ are recorded there)
  SolutionInfo& info;
  io::LoadHistory& history;
  const FvMesh& fv;
  const FreeStream& fs;
  const LoadReference& ref;
  const FlowConfig& flow;
  const Processes& processes;
  std::function<CheckError(long step, const BadStateError& e)> bad_state;
};

/// One step of the steady solve: the explicit time step (local or global Δt at the CFL
/// number) or the caller's update from the residual evaluated last, the loads of the new
/// state into the history, then the residual at the new state. Its first step only
/// evaluates the state the run starts from.
class SteadyStepper final : public Stepper {
 public:
  explicit SteadyStepper(SteadyContext c)
      : c_(std::move(c)), integrator_(c_.cfg.time_integrator, c_.fs.gas, c_.fv.cell_from_mesh), dudt_(c_.fv.n_cells),
        rhs_([this](const State& s, double, State& d) {
          if (!c_.processes) return c_.residual.evaluate(s, c_.frame, d);
          scratch_ = s;  // an integrator's stage: its halo from the owners
          c_.processes.exchange(scratch_);
          evaluate_agreed(c_.residual, c_.processes, scratch_, c_.frame, d);
        }),
        t_(c_.info.time) {}

  /// Freeze the limiter after the next time step: the evaluation at the new state records ψ
  /// (LimiterFreeze::freeze).
  void freeze_after_step() { freeze_pending_ = true; }
  /// Whether the last evaluation recorded the frozen limiter's ψ (at the current state).
  bool recorded_limiter() const { return recorded_; }

  StepRecord advance(long) override {
    if (evaluated_) step();
    const bool recording = c_.residual.recording();  // after the step: the update may freeze it
    try {
      if (c_.processes) c_.processes.exchange(c_.u);  // the update sees the halo too
      evaluate_agreed(c_.residual, c_.processes, c_.u, c_.frame, dudt_);
      if (recording) c_.u_frozen = c_.u;  // for a checkpoint: ψ are a function of this state
    } catch (const BadStateError& e) {
      throw c_.bad_state(c_.info.step, e);
    }
    evaluated_ = true;
    recorded_ = recording;
    StepRecord r;
    r.residual = c_.processes.whole_norms(dudt_);
    r.cfl = !c_.use_update ? c_.cfg.cfl : c_.update.cfl ? c_.update.cfl() : std::numeric_limits<double>::quiet_NaN();
    r.loads = {coefficients_at(c_.history, c_.history.n_rows() - 1)};
    return r;
  }

 private:
  void step() {
    const bool global_dt = !c_.use_update && !c_.cfg.local_time_stepping;
    StepSize dt;
    if (c_.use_update) {
      // Pseudo-time iterations: no physical time passes.
    } else if (c_.cfg.local_time_stepping) {
      c_.residual.residual().local_time_steps(c_.cfg.cfl, dt_local_);
      dt.local = dt_local_;
    } else {
      dt.global = c_.residual.residual().time_step(c_.cfg.cfl);
      if (c_.processes) dt.global = c_.processes.min(dt.global);  // one step for the whole mesh
    }
    try {
      if (c_.use_update) c_.update.advance(c_.residual, c_.frame, c_.u, dudt_);
      else integrator_.step(c_.u, t_, dt, dudt_, rhs_);
    } catch (const BadStateError& e) {
      throw c_.bad_state(c_.info.step + 1, e);
    }
    if (freeze_pending_) {  // after the step: the next evaluation, at the new state, records ψ
      c_.residual.freeze();  // (limiter_freeze.hpp)
      freeze_pending_ = false;
    }
    ++c_.info.step;
    if (global_dt) t_ += dt.global;
    c_.info.time = t_;
    append_loads(c_.history, c_.info.step, t_, c_.flow.alpha_deg, c_.flow.phi_deg, 0, 0, 0,
                 c_.processes.whole_loads(c_.fv, c_.u, c_.fs, c_.ref));
  }

  SteadyContext c_;
  TimeIntegrator integrator_;
  State dudt_, scratch_;
  std::vector<double> dt_local_;
  RhsFunction rhs_;
  double t_;
  bool evaluated_ = false;
  bool freeze_pending_ = false;
  bool recorded_ = false;
};

/// Each step's row of residuals.csv.
class ResidualRows final : public StepObserver {
 public:
  explicit ResidualRows(io::ResidualHistory& residuals) : residuals_(residuals) {}
  void after_step(const StepRecord& r, bool) override {
    io::ResidualRow row;
    row.iteration = r.step;
    for (std::size_t k = 0; k < r.residual.size(); ++k) row.residual[k] = r.residual[k];
    if (!std::isnan(r.cfl)) row.cfl = r.cfl;
    if (!std::isinf(r.load_change)) row.load_change = r.load_change;
    residuals_.append(row);
  }

 private:
  io::ResidualHistory& residuals_;
};

/// The progress line every print_interval steps and at the last: residual drop, loads,
/// their change, the cost per step and the time left, estimated from the criteria that do
/// not hold yet at their recent rates (ConvergenceTrend).
class SteadyProgress final : public StepObserver {
 public:
  SteadyProgress(std::FILE* log, const SolverConfig& cfg, long start_step, long first_step)
      : log_(log), cfg_(cfg), start_step_(start_step), first_step_(first_step), loop_start_(Clock::now()) {}
  void after_step(const StepRecord& r, bool last) override {
    const long steps_run = r.step - start_step_;
    if (!log_ || !(steps_run % cfg_.print_interval == 0 || last)) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - loop_start_).count();
    const bool full_window = !std::isinf(r.load_change);
    const double load_change = full_window ? r.load_change : 0.0;
    const bool residual_ok = cfg_.residual_drop <= 0.0 || r.residual_drop <= cfg_.residual_drop;
    const bool loads_ok = cfg_.load_tolerance <= 0.0 || (full_window && load_change <= cfg_.load_tolerance);
    trend_.add(r.step, std::log10(std::max(r.residual_drop, 1e-300)), elapsed);
    if (full_window) load_trend_.add(r.step, std::log10(std::max(load_change, 1e-300)), elapsed);
    // Steps until every criterion that does not hold yet would hold at its recent rate, at
    // the recent cost per step.
    const double recent_per_step = trend_.seconds_per_step();
    const double per_step = recent_per_step > 0.0 ? recent_per_step : steps_run > 0 ? elapsed / double(steps_run) : 0.0;
    long left = static_cast<long>(cfg_.max_steps) - (r.step - first_step_);
    long needed = 0;
    if (cfg_.residual_drop > 0.0 && !residual_ok) needed = std::max(needed, trend_.steps_to(std::log10(cfg_.residual_drop)));
    if (cfg_.load_tolerance > 0.0 && !loads_ok)
      needed = std::max(needed, full_window ? load_trend_.steps_to(std::log10(cfg_.load_tolerance))
                                            : static_cast<long>(cfg_.load_window) - steps_run);
    left = std::min(left, needed);
    const Coefficients& c = r.loads.front();
    std::fprintf(log_, "  step %7ld  res %.3e  CA %+.5f CN %+.5f Cm %+.5f  dC %.1e  %.3f s/step  left ~%s\n", r.step,
                 r.residual_drop, c[0], c[2], c[4], load_change, per_step,
                 hms(double(std::max(left, 0L)) * per_step).c_str());
    std::fflush(log_);
  }

 private:
  std::FILE* log_;
  const SolverConfig& cfg_;
  long start_step_, first_step_;
  Clock::time_point loop_start_;
  ConvergenceTrend trend_;       // log10 residual ratio at the print points
  ConvergenceTrend load_trend_;  // log10 load change at the print points (full windows only)
};

/// Freezes the limiter once the density residual has fallen by freeze_limiter_drop (after
/// the next step: SteadyStepper::freeze_after_step), to converge past its switching.
class LimiterFreezeSwitch final : public StepObserver {
 public:
  LimiterFreezeSwitch(double drop, const LimiterFreeze& residual, SteadyStepper& stepper, std::FILE* log)
      : drop_(drop), residual_(residual), stepper_(stepper), log_(log) {}
  void after_step(const StepRecord& r, bool last) override {
    if (last || !(drop_ > 0.0) || residual_.frozen() || !(r.residual_drop <= drop_)) return;
    stepper_.freeze_after_step();
    if (log_)
      std::fprintf(log_, "  step %7ld  limiter frozen (density residual %.3e <= freeze_limiter_drop)\n", r.step,
                   r.residual_drop);
  }

 private:
  double drop_;
  const LimiterFreeze& residual_;
  SteadyStepper& stepper_;
  std::FILE* log_;
};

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
  const Processes& processes = in.processes;
  if (processes && !(processes.whole && processes.gather && processes.part_of))
    throw InputError("solve_steady: a split solve needs the whole mesh, gather and part_of (Processes)");
  // The mesh of the files, and of the states read (a split solve's parts are taken from them).
  const FvMesh& files_fv = processes.files_mesh(fv);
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
  // A split solve resumes bit for bit only on as many processes (its sums' order).
  const std::string fingerprint = single_line(in.checkpoint_tag) + "|cells " + std::to_string(files_fv.n_cells) + "|" +
                                  (use_update ? "update " + single_line(in.update_name) : "explicit") +
                                  (processes ? "|processes " + std::to_string(processes.count) : std::string());
  Residual live_residual(fv, fs, cfg.scheme);
  LimiterFreeze residual(live_residual);  // the steady solve may freeze its limiter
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
  const std::vector<std::string> families = wall_families(files_fv);
  io::LoadHistory history = io::make_load_history(families, 0);
  auto ends_at = [&](long step) {
    return history.n_rows() > 0 && history.column("step").back() == static_cast<double>(step);
  };
  auto last_total = [&]() { return coefficients_at(history, history.n_rows() - 1); };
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
    resume = read_state_file(checkpoint_path, checkpoint_magic, files_fv.n_cells, why);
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
    u = processes.own_part(std::move(resume->levels[0]));
    if (limiter != "live") residual.freeze();
    if (limiter == "frozen") {  // ψ recorded again at the same state: the same values
      u_frozen = processes.own_part(std::move(resume->levels[1]));
      State scratch(fv.n_cells);
      residual.evaluate(u_frozen, frame, scratch);
    }
    if (use_update && in.update.restore) in.update.restore(*resume);
    rep.resumed_from_step = info.step;
    read_residuals();
    if (log) std::fprintf(log, "solve: resumed from its checkpoint %s at step %ld\n", checkpoint_path.c_str(), info.step);
  } else if (cfg.restart) {
    SolutionInfo saved;
    u = processes.own_part(read_solution(sol_path, files_fv, &saved));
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
    append_loads(history, info.step, info.time, in.flow.alpha_deg, in.flow.phi_deg, 0, 0, 0,
                 processes.whole_loads(fv, u, fs, ref));
  // The loads criterion: the change over load_window steps of this run, its two ends and the
  // steps between (a continued run's rows from the step it started from).
  Convergence convergence({cfg.residual_drop, cfg.load_tolerance}, static_cast<std::size_t>(cfg.load_window) + 1, 1);
  if (resume) {
    std::vector<Coefficients> earlier;  // before the step it continues from, which the loop evaluates again
    for (std::size_t row = 0; row < history.n_rows(); ++row) {
      const double step = history.column("step")[row];
      if (step >= static_cast<double>(first_step) && step < static_cast<double>(info.step)) earlier.push_back(coefficients_at(history, row));
    }
    convergence.restore(r0, {earlier});
  }

  // Split over processes: the whole state gathered, the files written by the writer alone.
  auto save = [&]() {
    const StatesToWrite state(processes, u);
    if (!state.writes()) return;
    write_solution(sol_path, *in.mesh, files_fv, state[0], fs, dim, frame, info, in.solver.field_precision, &residuals);
    io::write_load_history(csv_path, history);
    io::write_residual_history(residuals_path, residuals);
  };
  auto remove_checkpoint = [&]() {
    std::error_code ec;
    if (processes.writes()) std::filesystem::remove(checkpoint_path, ec);
  };
  // A bad state ends the run with the last good one saved.
  auto bad_state = [&](long step, const BadStateError& e) {
    remove_checkpoint();
    save();
    return CheckError("solve: step " + std::to_string(step) + ": " + e.what() + "; the last good state (step " +
                      std::to_string(info.step) + ") is saved in " + sol_path.string() +
                      " (set [solver] restart = true to continue from it, e.g. with a smaller cfl)");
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
    std::fprintf(log, "solve: %d cells%s, M %.4g, alpha %.4g deg, phi %.4g deg, %s + %s, %s, %d threads\n", files_fv.n_cells,
                 processes ? (" over " + std::to_string(processes.count) + " processes").c_str() : "",
                 in.flow.mach, in.flow.alpha_deg, in.flow.phi_deg, std::string(flux_scheme_name(cfg.scheme.flux)).c_str(),
                 std::string(limiter_name(cfg.scheme.limiter)).c_str(), stepping.c_str(), max_threads());

  // 2. The run loop: each step takes the time step (or the update) from the state the last
  //    one evaluated, then evaluates the residual at the new state; the first step of a run
  //    only evaluates the state it starts from.
  const long start_step = info.step;
  SteadyStepper stepper({residual, frame, cfg, in.update, use_update, u, u_frozen, info, history, fv, fs, ref,
                         in.flow, processes, bad_state});
  ResidualRows rows(residuals);
  SteadyProgress progress(log, cfg, start_step, first_step);
  LimiterFreezeSwitch freeze(cfg.freeze_limiter_drop, residual, stepper, log);
  auto last_checkpoint = Clock::now();
  // solution.cgns and the histories every output_interval steps, the checkpoint every
  // checkpoint interval and on a stop request (the histories first: a checkpoint never
  // outruns them), and the stop.
  ObserverFunction outputs([&](const StepRecord& r, bool last) {
    if (last || r.step == start_step) return;  // the loop's end saves; the first step only evaluates
    if (r.step % cfg.output_interval == 0) save();
    // A stop request or a due checkpoint of any process is every process's.
    const bool stop = processes.any(in.stop_requested && in.stop_requested());
    if (checkpoints && (stop || processes.any(in.checkpoint_interval_s > 0.0 &&
                                              std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                                                  in.checkpoint_interval_s))) {
      if (processes.writes()) {
        io::write_load_history(csv_path, history);
        io::write_residual_history(residuals_path, residuals);
      }
      // ψ recorded by the evaluation of this very state: "recording", so that a resumed run
      // records them again in the same evaluation (a frozen one differs in the last digit).
      const bool recording = residual.recording() || stepper.recorded_limiter();
      const bool frozen = residual.frozen() && !recording;
      SteadyUpdate::Fields fields{{"fingerprint", fingerprint},
                                  {"step", std::to_string(info.step)},
                                  {"time", exact_number(info.time)},
                                  {"first_residual", exact_number(convergence.first_residual())},
                                  {"first_step", std::to_string(first_step)},
                                  {"limiter", frozen ? "frozen" : recording ? "recording" : "live"}};
      if (use_update && in.update.save)
        for (auto& f : in.update.save()) fields.push_back(std::move(f));
      const State* const levels[] = {&u, &u_frozen};
      const StatesToWrite states(processes, std::span(levels, frozen ? 2 : 1));  // the whole mesh's
      if (states.writes()) write_state_file(checkpoint_path, checkpoint_magic, fields, states.states());
      last_checkpoint = Clock::now();
    }
    if (stop) {
      save();
      throw StoppedError("solve: stopped on request after step " + std::to_string(info.step) + "; the state is saved in " +
                         sol_path.string() +
                         (checkpoints ? " and its checkpoint in " + checkpoint_path.string() +
                                            ": the same command continues from it"
                                      : std::string(" (set [solver] restart = true to continue from it)")));
    }
  });
  StepObserver* const observers[] = {&rows, &progress, &freeze, &outputs};
  const auto loop_start = Clock::now();
  const RunOutcome out = run_steps(stepper, convergence, start_step - 1, first_step + cfg.max_steps, observers);
  remove_checkpoint();
  save();

  rep.converged = out.converged;
  rep.residual_ratio = out.residual_drop;
  rep.load_change = std::isinf(out.load_change) ? 0.0 : out.load_change;
  rep.reason = "max_steps";
  if (rep.converged) {
    char b[160];
    if (cfg.residual_drop > 0.0 && cfg.load_tolerance > 0.0)
      std::snprintf(b, sizeof b, "density residual fell by %.2g and loads steady (max change %.2g over %ld steps)",
                    rep.residual_ratio, rep.load_change, static_cast<long>(cfg.load_window));
    else if (cfg.residual_drop > 0.0)
      std::snprintf(b, sizeof b, "density residual fell by %.2g", rep.residual_ratio);
    else
      std::snprintf(b, sizeof b, "loads steady (max change %.2g over %ld steps)", rep.load_change,
                    static_cast<long>(cfg.load_window));
    rep.reason = b;
  }
  rep.steps = info.step;
  rep.total = last_total();
  rep.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  const double loop_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  const long steps_run = info.step - start_step;
  rep.us_per_cell_step = steps_run > 0 ? 1e6 * loop_s / (double(steps_run) * files_fv.n_cells) : 0.0;
  if (log)
    std::fprintf(log, "solve: %s after step %ld (%s); CA %.5f CN %.5f Cm %.5f; %.2f us per cell and step\n",
                 rep.converged ? "converged" : "stopped", rep.steps, rep.reason.c_str(), rep.total[0], rep.total[2],
                 rep.total[4], rep.us_per_cell_step);
  return rep;
}

}  // namespace dynstab::solver
