// Checkpoints of the time-marching motion runs (checkpoint.hpp).
#include "checkpoint.hpp"

#include <sstream>
#include <stdexcept>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/solver/state_file.hpp"

namespace dynstab::motion::detail {

namespace {

constexpr const char* magic = "dynstab motion checkpoint 1";
constexpr const char* iteration_magic = "dynstab motion iteration checkpoint 1";

// A loads window as one field: its coefficient sets, six numbers each, oldest first.
std::string window_field(const std::vector<solver::Coefficients>& window) {
  std::string text;
  for (const solver::Coefficients& c : window)
    for (double v : c) {
      if (!text.empty()) text += ' ';
      text += solver::exact_number(v);
    }
  return text;
}

std::vector<solver::Coefficients> parse_window(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> numbers;
  for (std::string word; in >> word;) numbers.push_back(std::stod(word));
  if (numbers.size() % 6 != 0) throw std::invalid_argument("a loads window of " + std::to_string(numbers.size()) + " numbers");
  std::vector<solver::Coefficients> window(numbers.size() / 6);
  for (std::size_t i = 0; i < numbers.size(); ++i) window[i / 6][i % 6] = numbers[i];
  return window;
}

}  // namespace

Checkpointer::Checkpointer(const Motion& motion, const RunSettings& s, const RunOutputs& outputs, double dt,
                           long steps_planned, solver::index_t n_cells)
    : enabled_(!outputs.checkpoint.empty() && s.checkpoint_interval_s > 0.0),
      path_(outputs.checkpoint),
      n_cells_(s.processes ? s.processes.whole->n_cells : n_cells),  // the file holds the whole mesh's states
      processes_(s.processes),
      interval_s_(s.checkpoint_interval_s),
      last_(std::chrono::steady_clock::now()) {
  // Everything that fixes the sequence of states; the caller's tag covers the start.
  fingerprint_ = solver::single_line(outputs.checkpoint_tag) + "|motion " + motion.name() + "|method " +
                 std::string(implicit::method_name(s.method)) + "|scheme " +
                 std::string(solver::time_scheme_name(s.time_scheme)) + "|dt " + solver::exact_number(dt) + "|steps " +
                 std::to_string(steps_planned) + "|max_steps " + std::to_string(s.max_steps) + "|cells " +
                 std::to_string(n_cells_) + "|max_inner " + std::to_string(s.max_inner) + "|frames " +
                 std::to_string(s.frames);
  if (s.processes) fingerprint_ += "|processes " + std::to_string(s.processes.count);  // the sums' order
  if (s.method == implicit::Method::dual_time) fingerprint_ += "|inner_rate_drop " + solver::exact_number(s.inner_rate_drop);
}

std::optional<Checkpoint> Checkpointer::load(std::size_t levels, std::string& note) const {
  note.clear();
  if (!enabled_ || !std::filesystem::exists(path_)) return std::nullopt;
  std::string why;
  std::optional<solver::StateFile> f = solver::read_state_file(path_, magic, n_cells_, why);
  auto fail = [&](const std::string& what) {
    note = path_.string() + ": not resumed: " + what;
    return std::nullopt;
  };
  if (!f) return fail(why);
  const std::string* fingerprint = f->find("fingerprint");
  if (!fingerprint || *fingerprint != fingerprint_)
    return fail("it is of another run (" + (fingerprint ? *fingerprint : std::string()) + ")");
  if (f->levels.size() != levels) return fail("its time levels differ");
  Checkpoint c;
  try {
    c.step = std::stol(f->at("step"));
    c.dt_previous = std::stod(f->at("dt_previous"));
    c.wall_s = std::stod(f->at("wall_s"));
    c.step_s = std::stod(f->at("step_s"));
    c.output_s = std::stod(f->at("output_s"));
    c.max_courant = std::stod(f->at("max_courant"));
    c.inner_iterations = std::stol(f->at("inner_iterations"));
    c.unconverged_steps = std::stol(f->at("unconverged_steps"));
  } catch (const std::exception&) {
    return fail("a counter is missing or unreadable");
  }
  for (solver::State& level : f->levels) c.levels.push_back(processes_.own_part(std::move(level)));
  return c;
}

bool Checkpointer::due() const {
  return enabled_ &&
         processes_.any(std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= interval_s_);
}

void Checkpointer::save(const Checkpoint& c, std::span<const solver::State* const> levels) {
  using solver::exact_number;
  const solver::StatesToWrite written(processes_, levels);  // split: the whole mesh's, on the writer
  last_ = std::chrono::steady_clock::now();
  if (!written.writes()) return;
  for (const solver::State* u : written.states())
    if (u->size() != n_cells_) throw InputError(path_.string() + ": checkpoint state does not match the mesh");
  solver::write_state_file(path_, magic,
                           {{"fingerprint", fingerprint_},
                            {"step", std::to_string(c.step)},
                            {"dt_previous", exact_number(c.dt_previous)},
                            {"wall_s", exact_number(c.wall_s)},
                            {"step_s", exact_number(c.step_s)},
                            {"output_s", exact_number(c.output_s)},
                            {"max_courant", exact_number(c.max_courant)},
                            {"inner_iterations", std::to_string(c.inner_iterations)},
                            {"unconverged_steps", std::to_string(c.unconverged_steps)}},
                           written.states());
}

void Checkpointer::remove() const {
  if (path_.empty() || !processes_.writes()) return;  // also a stale one when checkpoints are off now
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::unique_ptr<Recorder> start_recorder(const Motion& motion, solver::Residual& residual,
                                         const solver::LoadReference& ref, const RunOutputs& outputs,
                                         const RunSettings& s, long last_step, RunStats& stats,
                                         const std::function<void(const StepRecord&)>& on_step,
                                         Checkpointer& checkpoints, std::optional<Checkpoint>& start) {
  const bool resumable = checkpoints.enabled();
  if (start) {
    // Split over processes the writer alone reads the partial outputs: whether they reach
    // the checkpoint is its answer, for every process.
    std::unique_ptr<Recorder> r;
    std::string why;
    try {
      r = std::make_unique<Recorder>(motion, residual, ref, outputs, s.frames, stats.steps_planned, last_step, stats,
                                     on_step, s.processes, resumable, start->step);
    } catch (const IoError& e) {
      why = e.what();
    }
    if (!s.processes.any(!why.empty())) {
      stats.resumed_from_step = stats.steps = start->step;
      stats.wall_s = start->wall_s, stats.step_s = start->step_s, stats.output_s = start->output_s;
      stats.max_courant = start->max_courant;
      stats.inner_iterations = start->inner_iterations, stats.unconverged_steps = start->unconverged_steps;
      return r;
    }
    stats.resume_note = std::string("checkpoint at step ") + std::to_string(start->step) + " not resumed: " +
                        (why.empty() ? "the writing process's outputs do not reach it" : why);
    start.reset();
  }
  return std::make_unique<Recorder>(motion, residual, ref, outputs, s.frames, stats.steps_planned, last_step, stats,
                                    on_step, s.processes, resumable);
}

void checkpoint_or_stop(const Motion& motion, const RunSettings& s, Checkpointer& checkpoints, Recorder& recorder,
                        RunStats& stats, long last_step, double wall_s, double dt_previous,
                        std::span<const solver::State* const> levels) {
  if (stats.steps >= last_step) return;  // the run ends here anyway
  const bool stop = s.processes.any(s.stop_requested && s.stop_requested());
  if (checkpoints.enabled() && (stop || checkpoints.due())) {
    recorder.flush();
    Checkpoint c;
    c.step = stats.steps;
    c.dt_previous = dt_previous;
    c.wall_s = wall_s, c.step_s = stats.step_s, c.output_s = stats.output_s, c.max_courant = stats.max_courant;
    c.inner_iterations = stats.inner_iterations, c.unconverged_steps = stats.unconverged_steps;
    checkpoints.save(c, levels);
    ++stats.checkpoints;
  }
  if (stop)
    throw StoppedError("motion " + motion.name() + ": stopped on request after step " + std::to_string(stats.steps) +
                       " of " + std::to_string(last_step) +
                       (checkpoints.enabled() ? "; its checkpoint is saved: the same command continues from it"
                                              : " (no checkpoint: it starts afresh)"));
}

RunStats march(const Motion& motion, solver::Residual& residual, const solver::LoadReference& ref,
               const RunSettings& s, const RunOutputs& outputs, const std::function<void(const StepRecord&)>& on_step,
               RunStats stats, std::size_t levels, std::chrono::steady_clock::time_point t_start,
               const MakeStepper& make_stepper) {
  auto wall_since = [&t_start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  const double dt = stats.dt;
  const long n_steps = s.max_steps > 0 ? std::min(s.max_steps, stats.steps_planned) : stats.steps_planned;
  Checkpointer checkpoints(motion, s, outputs, dt, stats.steps_planned, residual.mesh().n_cells);
  std::optional<Checkpoint> start = checkpoints.load(levels, stats.resume_note);
  const auto recorder = start_recorder(motion, residual, ref, outputs, s, n_steps, stats, on_step, checkpoints, start);
  const double wall_before = stats.wall_s;  // of the run before its checkpoint
  const std::unique_ptr<MarchingStepper> stepper = make_stepper(start, *recorder, stats);
  solver::ObserverFunction outputs_after([&](const solver::StepRecord& r, bool) {
    const double t = static_cast<double>(r.step) * dt;
    recorder->record(r.step, t, motion.at(t), stepper->state(), stepper->step_loads(), stepper->inner_iterations());
    const std::vector<const solver::State*> time_levels = stepper->levels();
    checkpoint_or_stop(motion, s, checkpoints, *recorder, stats, n_steps, wall_before + wall_since(),
                       stepper->dt_previous(), time_levels);
  });
  solver::StepObserver* const observers[] = {&outputs_after};
  solver::run_steps(*stepper, stats.steps, n_steps, observers);
  recorder->commit();
  checkpoints.remove();
  stats.wall_s = wall_before + wall_since();
  return stats;
}

IterationCheckpointer::IterationCheckpointer(const Motion& motion, const RunSettings& s, const RunOutputs& outputs,
                                             solver::index_t n_cells)
    : motion_(motion),
      settings_(s),
      enabled_(!outputs.checkpoint.empty() && s.checkpoint_interval_s > 0.0),
      path_(outputs.checkpoint),
      n_cells_(s.processes ? s.processes.whole->n_cells : n_cells),
      last_(std::chrono::steady_clock::now()) {
  // What fixes the sequence of iterates besides the caller's tag (which covers the start);
  // split over processes, their count (the order of the sums). The file holds the whole
  // mesh's states, whatever the split.
  using solver::exact_number;
  fingerprint_ = solver::single_line(outputs.checkpoint_tag) + "|motion " + motion.name() + "|method " +
                 std::string(implicit::method_name(s.method)) + "|cells " + std::to_string(n_cells_) +
                 "|max_iterations " + std::to_string(s.max_iterations) + "|residual_drop " +
                 exact_number(s.residual_drop) + "|loads_tolerance " + exact_number(s.loads_tolerance);
  if (s.method == implicit::Method::time_spectral) fingerprint_ += "|instances " + std::to_string(s.instances);
  if (s.processes) fingerprint_ += "|processes " + std::to_string(s.processes.count);
}

std::optional<IterationCheckpoint> IterationCheckpointer::load(std::size_t levels, std::string& note) const {
  note.clear();
  if (!enabled_ || !std::filesystem::exists(path_)) return std::nullopt;
  std::string why;
  std::optional<solver::StateFile> f = solver::read_state_file(path_, iteration_magic, n_cells_, why);
  auto fail = [&](const std::string& what) {
    note = path_.string() + ": not resumed: " + what + "; starting afresh";
    return std::nullopt;
  };
  if (!f) return fail(why);
  const std::string* fingerprint = f->find("fingerprint");
  if (!fingerprint || *fingerprint != fingerprint_)
    return fail("it is of another run (" + (fingerprint ? *fingerprint : std::string()) + ")");
  if (f->levels.size() != levels)
    return fail("it has " + std::to_string(f->levels.size()) + " states, not " + std::to_string(levels));
  IterationCheckpoint c;
  try {
    c.progress.iteration = std::stoi(f->at("iteration"));
    c.progress.cfl = std::stod(f->at("cfl"));
    c.progress.first_residual = std::stod(f->at("first_residual"));
    c.solve_s = std::stod(f->at("solve_s"));
    const long windows = std::stol(f->at("windows"));
    for (long w = 0; w < windows; ++w) c.progress.windows.push_back(parse_window(f->at("window." + std::to_string(w))));
  } catch (const std::exception&) {
    return fail("a counter or loads window is missing or unreadable");
  }
  if (c.progress.iteration < 1 || c.progress.iteration >= settings_.max_iterations)
    return fail("its iteration " + std::to_string(c.progress.iteration) + " is out of range");
  for (solver::State& level : f->levels) c.levels.push_back(settings_.processes.own_part(std::move(level)));
  return c;
}

void IterationCheckpointer::after_iteration(const implicit::PseudoTimeProgress& p, double solve_s,
                                            std::span<const solver::State* const> levels, RunStats& stats) {
  const solver::Processes& processes = settings_.processes;
  const bool stop = processes.any(settings_.stop_requested && settings_.stop_requested());
  const bool due = enabled_ && processes.any(std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >=
                                             settings_.checkpoint_interval_s);
  if (enabled_ && (stop || due)) {
    using solver::exact_number;
    std::vector<std::pair<std::string, std::string>> fields{{"fingerprint", fingerprint_},
                                                            {"iteration", std::to_string(p.iteration)},
                                                            {"cfl", exact_number(p.cfl)},
                                                            {"first_residual", exact_number(p.first_residual)},
                                                            {"solve_s", exact_number(solve_s)},
                                                            {"windows", std::to_string(p.windows.size())}};
    for (std::size_t w = 0; w < p.windows.size(); ++w)
      fields.emplace_back("window." + std::to_string(w), window_field(p.windows[w]));
    const solver::StatesToWrite written(processes, levels);  // split: the whole mesh's, on the writer
    if (written.writes()) solver::write_state_file(path_, iteration_magic, fields, written.states());
    last_ = std::chrono::steady_clock::now();
    ++stats.checkpoints;
  }
  if (stop)
    throw StoppedError("motion " + motion_.name() + ": stopped on request at iteration " + std::to_string(p.iteration) +
                       " (method \"" + std::string(implicit::method_name(settings_.method)) + "\"" +
                       (enabled_ ? "); its checkpoint is saved: the same command continues from it"
                                 : ", no checkpoint: the same command starts it afresh)"));
}

void IterationCheckpointer::remove() const {
  if (path_.empty() || !settings_.processes.writes()) return;  // also a stale one when checkpoints are off now
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace dynstab::motion::detail
